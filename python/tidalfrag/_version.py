"""The package version: the project VERSION of CMakeLists.txt (`tidalfrag --version`),
held equal to it by the test python.version."""
__version__ = "0.2.0"
