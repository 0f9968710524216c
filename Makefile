# make          build the module, every example and the test runner
# make run      run every figure program with its defaults (the paper's parameters) into out/
# make test     six stages, each run whatever the others give (scripts/test-stages): the doctest
#               suite, every example once on small inputs, the plot scripts on their CSVs, the
#               documents against the programs, the pictures' data, the starter scene (make check: same)
# make plots    run the figure programs (quick settings) into out/, then render plots/*.png with gnuplot
# make figures  draw the pictures the pages show into docs/figures/ (committed; needs gnuplot)
# make bench    the speed ratios (a few minutes)
# make results  re-run the timed studies into docs/results-generated.md, refresh docs' checked blocks
# make sanitize the suite and every example built with AddressSanitizer and UBSan, and run
# make clean
#
# CXXFLAGS is yours to override (make CXXFLAGS=-O0); the language level, the warnings and
# -ffp-contract=off stay on. The default: -O3 and the machine's own vector instructions
# (-march=native, where the compiler accepts it; PORTABLE=1 leaves it out, for binaries that run
# on any x86-64 or ARM machine of the family). Neither can change a result: -ffp-contract=off
# keeps every a·b + c two roundings (no fused multiply-add, which clang would otherwise use), and
# without -ffast-math no sum is reordered, so a vector loop computes the same operations in the
# same order as a scalar one (docs/speed.md; scripts/check-docs passes unchanged either way).
# Build on every core by default (a fresh `make test` compiles a dozen programs and the suite).
MAKEFLAGS += -j$(shell nproc 2>/dev/null || echo 2)
CXX      ?= g++
NATIVE   := $(if $(PORTABLE),,$(shell $(CXX) -march=native -x c++ -fsyntax-only /dev/null 2>/dev/null && echo -march=native))
# No -g by default: debug information is a third of the compile time here; for gdb,
# make clean && make CXXFLAGS="-O0 -g" (a CXXFLAGS of yours applies to every file).
CXXFLAGS ?= -O3 $(NATIVE)
# With the default CXXFLAGS, two kinds of file are compiled at a lower level (after CXXFLAGS:
# the last -O wins), for they are compiled far more often than their own code runs long:
#   the test files at -O0 (TEST_OPT): what they time or march is in the objects below, at -O3;
#   -O0 takes a fifth less to compile than -O1, and the suite about 1.5 s more to run;
#   the programs' own files at -O1 (PROGRAM_OPT): they read options, call the library and write
#   files, and their loops run in sph.o and the shared objects; a third less to compile, the same
#   run times. Not bench: it times loops of its own (its baselines).
# Every result is the same bits at any level (no -ffast-math: no reordering at any level).
ifeq ($(origin CXXFLAGS),file)
TEST_OPT    ?= -O0
PROGRAM_OPT ?= -O1
endif
HOT_PROGRAMS := examples/studies/bench.o
# Quiet unless V=1 (make V=1 shows every command): a compile prints nothing but its warnings.
Q        := $(if $(V),,@)
WARN     := -std=c++17 -Wall -Wextra -pedantic -ffp-contract=off
FLAGS     = $(WARN) $(CXXFLAGS)
# Each compile also writes which headers it read (-MMD -MP, into FILE.d beside its output), and
# make reads those back: an edit rebuilds only what includes the file edited.
DEP       = -MMD -MP -MF $@.d -MT $@

# The folders of examples/ by role: figures/ (a program per figure of the paper) and studies/ (the
# programs beyond it) hold the programs; scenes/, operators/ and support/ what they share. Every
# program is built as examples/NAME, where the README's commands expect it.
PROGRAM_SRC := $(wildcard examples/figures/*.cpp examples/studies/*.cpp)
EXAMPLES := $(addprefix examples/,$(notdir $(PROGRAM_SRC:.cpp=)))
TEST_SRC := $(wildcard tests/*.cpp)
TEST_OBJ := $(TEST_SRC:.cpp=.o)
FIGURES  := fig1_interpolation fig2_first_derivative fig3_second_derivative fig4_stress_wave fig5_heat

.PHONY: all run test check plots figures bench results sanitize clean doctest
all: $(EXAMPLES) tests/run_tests

# Every file but sph.cpp and tests/main.cpp reads the standard headers from a precompiled header
# first (examples/support/std.hpp, with g++ only: clang takes a g++ .gch for an error): about
# 0.35 s of each compile, a fifth of a fresh build. g++ takes from the folder std.hpp.gch/ one
# whose options fit the file's (optimized.gch: the optimizing levels'; test.gch: the tests'
# -O0), and reads std.hpp itself if none does. (sph.cpp reads its few headers itself: the core
# builds alone, with nothing of examples/.)
STD      := examples/support/std.hpp
PCH      := $(if $(shell $(CXX) --version 2>/dev/null | grep -q -i clang || echo g++),$(STD).gch/optimized.gch $(STD).gch/test.gch)
STD_FIRST = $(if $(PCH),-include $(STD))
$(STD).gch/optimized.gch: $(STD)
	$(Q)mkdir -p $(@D) && $(CXX) $(FLAGS) -x c++-header $< -o $@
$(STD).gch/test.gch: $(STD)
	$(Q)mkdir -p $(@D) && $(CXX) $(FLAGS) $(TEST_OPT) -x c++-header $< -o $@

sph.o: sph.cpp
	$(Q)$(CXX) $(FLAGS) $(DEP) -c $< -o $@

# The examples' shared code, compiled once and linked into every program (and, but for the huge
# pages, into the test runner): every .cpp of scenes/, operators/ and support/.
SHARED   := $(patsubst %.cpp,%.o,$(filter-out examples/support/huge_pages.cpp,$(wildcard examples/scenes/*.cpp examples/operators/*.cpp examples/support/*.cpp)))
PAGES    := examples/support/huge_pages.o
examples/%.o: examples/%.cpp $(PCH)
	$(Q)$(CXX) $(FLAGS) $(if $(filter $(SHARED) $(PAGES) $(HOT_PROGRAMS),$@),,$(PROGRAM_OPT)) $(STD_FIRST) $(DEP) -I. -c $< -o $@

# A program is its own object linked with the shared ones: an edit of shared code recompiles that
# code and relinks the programs, and recompiles only the programs that include what was edited.
# (The objects are named here so that make keeps them: an object only a pattern rule mentions
# is deleted after the build, and the next make would compile every program again.)
.SECONDARY: $(PAGES) $(PROGRAM_SRC:.cpp=.o)
define program
examples/$(notdir $(1:.cpp=)): $(1:.cpp=.o) sph.o $(PAGES) $(SHARED)
	$(Q)$$(CXX) $$(FLAGS) $$< sph.o $(PAGES) $(SHARED) -o $$@
endef
$(foreach p,$(PROGRAM_SRC),$(eval $(call program,$(p))))

# doctest is taken from Debian's doctest-dev; scripts/need-doctest installs it when missing.
doctest:
	@scripts/need-doctest

# The test files at TEST_OPT (above). Not main.cpp: it compiles doctest's own code, and parses
# little else.
tests/main.o: tests/main.cpp | doctest
	$(Q)$(CXX) $(FLAGS) $(TEST_OPT) $(DEP) -I. -c $< -o $@
tests/%.o: tests/%.cpp $(PCH) | doctest
	$(Q)$(CXX) $(FLAGS) $(TEST_OPT) $(STD_FIRST) $(DEP) -I. -c $< -o $@

# The list of test files, rewritten only when it changes: a test file deleted relinks the runner
# (its remaining objects are all older than the runner, so make would keep the stale one).
TEST_LIST := tests/run_tests.sources
$(shell echo $(TEST_SRC) | cmp -s - $(TEST_LIST) 2>/dev/null || echo $(TEST_SRC) > $(TEST_LIST))
tests/run_tests: $(TEST_OBJ) sph.o $(SHARED) $(TEST_LIST)
	$(Q)$(CXX) $(FLAGS) $(TEST_OBJ) sph.o $(SHARED) -o $@

run: $(EXAMPLES)
	@for f in $(FIGURES); do if [ -x examples/$$f ]; then echo "== examples/$$f"; ./examples/$$f || exit 1; fi; done

# Every stage runs, whatever an earlier one gave; then the list of those that failed, if any.
export VERBOSE
test check: tests/run_tests $(EXAMPLES)
	@SKELETON_FLAGS='$(FLAGS) $(TEST_OPT) $(STD_FIRST)' scripts/test-stages

plots: $(EXAMPLES)
	scripts/plots

# The pictures the pages show (docs/figures/, committed): the five figures at the paper's
# parameters, drawn small; make test checks that their data are today's.
figures: $(EXAMPLES)
	scripts/figures

bench: $(EXAMPLES)
	CXX='$(CXX)' BENCH_FLAGS='$(FLAGS)' scripts/bench

results: $(EXAMPLES)
	scripts/results

# make sanitize: sph.cpp, the test suite and every example built with AddressSanitizer and UBSan
# into build-san/ (the examples in parallel), then the suite and scripts/smoke run with those
# binaries; any finding (UBSan halts on the first, ASan reports leaks) fails the target.
SAN     := -O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer
SAN_SHARED = $(addprefix build-san/,$(notdir $(SHARED)))
SAN_ENV := UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ASAN_OPTIONS=detect_leaks=1
sanitize: | doctest
	mkdir -p build-san/examples
	$(CXX) $(WARN) $(SAN) -c sph.cpp -o build-san/sph.o
	for f in $(SHARED:.o=); do $(CXX) $(WARN) $(SAN) -I. -c $$f.cpp -o build-san/$$(basename $$f).o || exit 1; done
	printf '%s\n' $(PROGRAM_SRC:.cpp=) | xargs -P "$$(nproc 2>/dev/null || echo 2)" -I{} sh -c \
	  '$(CXX) $(WARN) $(SAN) -I. {}.cpp build-san/sph.o $(SAN_SHARED) -o build-san/examples/$$(basename {})'
	$(CXX) $(WARN) $(SAN) -I. $(TEST_SRC) build-san/sph.o $(SAN_SHARED) -o build-san/run_tests
	$(SAN_ENV) EXAMPLES=build-san/examples ./build-san/run_tests
	$(SAN_ENV) SANITIZED=1 EXAMPLES=build-san/examples scripts/smoke

clean:
	rm -f sph.o examples/*/*.o $(TEST_OBJ) tests/run_tests $(TEST_LIST) $(EXAMPLES) *.d examples/*/*.d tests/*.d
	rm -rf out build-san plots $(STD).gch

-include $(wildcard *.d examples/*/*.d tests/*.d)
