// tests/plugins/dependency.cpp — the library missing_dependency links against; it is built
// into a folder that is on no runtime search path.
int plexus_test_dependency_function() { return 1; }
