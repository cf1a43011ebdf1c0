// The owner of the precompiled header the GoogleTest programs reuse (cmake/precompiled_headers.cmake).
int main() { return 0; }
