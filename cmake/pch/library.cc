// The owner of the precompiled header the project's libraries reuse (cmake/precompiled_headers.cmake).
