// std.hpp — the standard headers the test files and the headers they include use, compiled once
// into a precompiled header (tests/std.hpp.gch, by the Makefile, with g++) and read first by every
// test file but main.cpp: about a quarter of a second of each file's compile (5 s in all). Each file still
// includes what it uses; `make sanitize`, which builds without it, checks that. (No #pragma once:
// the header is compiled as a file of its own, and read once, by -include.)
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <complex>
#include <csignal>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>
