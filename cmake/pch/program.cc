// The owner of the precompiled header the project's programs reuse (cmake/precompiled_headers.cmake).
int main() { return 0; }
