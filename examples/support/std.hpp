// std.hpp — the standard headers the examples and the tests use, compiled once a level of -O into
// precompiled headers (std.hpp.gch/, by the Makefile, with g++) and read first by every file of
// examples/ and tests/ but tests/main.cpp: about 0.35 s of each compile, a fifth of a fresh build.
// It is not a header to include: each file still includes what it uses, and `make sanitize`, which
// builds without it, checks that. (No #pragma once: the header is compiled as a file of its own,
// and read once, by -include.)
#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cfloat>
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
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <new>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>
