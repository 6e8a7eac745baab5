// CppUTest entry point shared by every suite. STL and Eigen headers must come before CppUTest's
// (its leak detector's new macro breaks them otherwise): suites include them first.
#include "CppUTest/CommandLineTestRunner.h"

int main(int argc, char** argv) { return CommandLineTestRunner::RunAllTests(argc, argv); }
