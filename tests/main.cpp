// The test runner: doctest's own main (Debian's doctest-dev, <doctest/doctest.h>).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>
