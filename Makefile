# ravac - plain make. `make` builds everything into build/, `make test` runs every check.
CC      ?= cc
CXX     ?= c++
CLANG   ?= clang
CLANGXX ?= clang++
WARN     = -Wall -Wextra -Wpedantic -Werror
CFLAGS  ?= -O2 -g
CXXFLAGS?= -O2 -g
SAN      = -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
B        = build
HEADER   = ravac.h

TEST_SRC = tests/test_main.cpp tests/test_util.cpp tests/test_shape.cpp \
           tests/test_geodesic.cpp tests/test_assign.cpp tests/test_sample.cpp \
           tests/test_mesh_io.cpp tests/test_match.cpp tests/test_hpp.cpp tests/test_degenerate.cpp \
           tests/test_internal.cpp
TEST_HDR = tests/test_util.h examples/mesh_io.h

PROGRAMS = $(B)/ravac-match $(B)/ravac-tests $(B)/minimal $(B)/ravac-bench $(B)/bench-geodesic \
           $(B)/bench-assign $(B)/bench-memory $(B)/bench-hpp $(B)/ravac-make-pair $(B)/libravac.so

.PHONY: all test demo sanitize check-compile clean shared check-symbols install fuzz tsan
PREFIX  ?= /usr/local
VERSION  = $(shell awk '/^\#define RAVAC_VERSION_(MAJOR|MINOR|PATCH) / { v = v (v == "" ? "" : ".") $$3 } END { print v }' $(HEADER))
all: $(PROGRAMS)

$(B):
	@mkdir -p $(B)

# the one translation unit with the implementation, as C99
$(B)/ravac.o: ravac.c $(HEADER) | $(B)
	$(CC) -std=c99 $(WARN) $(CFLAGS) -I. -c ravac.c -o $@

$(B)/ravac-asan.o: ravac.c $(HEADER) | $(B)
	$(CC) -std=c99 $(WARN) -O1 -g $(SAN) -I. -c ravac.c -o $@

$(B)/ravac-tests: $(TEST_SRC) $(TEST_HDR) $(B)/ravac.o
	$(CXX) -std=c++17 $(WARN) $(CXXFLAGS) -I. -Iexamples $(TEST_SRC) $(B)/ravac.o -lpthread -o $@

$(B)/ravac-tests-asan: $(TEST_SRC) $(TEST_HDR) $(B)/ravac-asan.o
	$(CXX) -std=c++17 $(WARN) -O1 -g $(SAN) -I. -Iexamples $(TEST_SRC) $(B)/ravac-asan.o -lpthread -o $@

# libravac.so from the one-line ravac.c, exporting only the public API (ravac.h keeps a
# predefined RAVAC_API); check-symbols verifies that.
SHARED_API = '-DRAVAC_API=__attribute__((visibility("default"))) extern'
$(B)/libravac.so: ravac.c $(HEADER) | $(B)
	$(CC) -std=c99 $(WARN) $(CFLAGS) -fPIC -shared -fvisibility=hidden $(SHARED_API) -I. \
	  ravac.c -lm -Wl,-soname,libravac.so.0 -o $@
shared: $(B)/libravac.so
check-symbols: $(B)/libravac.so
	@sh tests/check_symbols.sh $(B)/libravac.so

# make install PREFIX=...: headers, the shared library, pkg-config and CMake package files
install: $(B)/libravac.so
	mkdir -p $(DESTDIR)$(PREFIX)/include $(DESTDIR)$(PREFIX)/lib/pkgconfig \
	  $(DESTDIR)$(PREFIX)/lib/cmake/ravac
	cp ravac.h ravac.hpp $(DESTDIR)$(PREFIX)/include/
	cp $(B)/libravac.so $(DESTDIR)$(PREFIX)/lib/libravac.so.$(VERSION)
	ln -sf libravac.so.$(VERSION) $(DESTDIR)$(PREFIX)/lib/libravac.so.0
	ln -sf libravac.so.0 $(DESTDIR)$(PREFIX)/lib/libravac.so
	sed -e 's|@RAVAC_PC_PREFIX@|$(PREFIX)|' -e 's|@RAVAC_PC_LIBDIR@|$${prefix}/lib|' \
	  -e 's|@RAVAC_PC_INCLUDEDIR@|$${prefix}/include|' -e 's|@RAVAC_PC_VERSION@|$(VERSION)|' \
	  -e 's|@RAVAC_PC_DESCRIPTION@|Partial 3-D shape correspondence from shape extremities|' \
	  ravac.pc.in > $(DESTDIR)$(PREFIX)/lib/pkgconfig/ravac.pc
	sed -e 's|@VERSION@|$(VERSION)|' cmake/ravacConfig-make.cmake.in \
	  > $(DESTDIR)$(PREFIX)/lib/cmake/ravac/ravacConfig.cmake
	sed -e 's|@VERSION@|$(VERSION)|' cmake/ravacConfigVersion-make.cmake.in \
	  > $(DESTDIR)$(PREFIX)/lib/cmake/ravac/ravacConfigVersion.cmake

# libFuzzer harness (clang): make fuzz [FUZZ_SECONDS=120]
FUZZ_SECONDS ?= 120
$(B)/fuzz-ravac: tests/fuzz/fuzz_ravac.c $(HEADER) | $(B)
	$(CLANG) -std=c99 $(WARN) -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
	  -I. tests/fuzz/fuzz_ravac.c -lm -o $@
fuzz: $(B)/fuzz-ravac
	@sh tests/fuzz/run.sh $(B) $(FUZZ_SECONDS)

# the command-line tool users meet first
$(B)/ravac-match: examples/ravac_match.c examples/mesh_io.h examples/picture.h $(B)/ravac.o
	$(CC) -std=c99 $(WARN) $(CFLAGS) -I. -Iexamples examples/ravac_match.c $(B)/ravac.o -lm -lpthread -o $@

# the README's demo pair, generated (no data files to license)
$(B)/ravac-make-pair: examples/make_pair.c | $(B)
	$(CC) -std=c99 $(WARN) $(CFLAGS) examples/make_pair.c -lm -o $@

$(B)/data/creature.obj: $(B)/ravac-make-pair
	@mkdir -p $(B)/data
	$(B)/ravac-make-pair $(B)/data

# The main job: match the demo pair.
demo: $(B)/ravac-match $(B)/data/creature.obj
	$(B)/ravac-match $(B)/data/creature.obj $(B)/data/creature-part.obj --out -

$(B)/minimal: examples/minimal.c $(B)/ravac.o
	$(CC) -std=c99 $(WARN) $(CFLAGS) -I. examples/minimal.c $(B)/ravac.o -lm -o $@

# benchmarks: programs, never tests
$(B)/bench-geodesic: examples/bench_geodesic.cpp $(B)/ravac.o
	$(CXX) -std=c++17 $(WARN) $(CXXFLAGS) -I. examples/bench_geodesic.cpp $(B)/ravac.o -o $@

$(B)/bench-assign: examples/bench_assign.cpp $(B)/ravac.o
	$(CXX) -std=c++17 $(WARN) $(CXXFLAGS) -I. examples/bench_assign.cpp $(B)/ravac.o -o $@

$(B)/bench-hpp: examples/bench_hpp.cpp examples/mesh_io.h ravac.hpp $(B)/ravac.o
	$(CXX) -std=c++17 $(WARN) $(CXXFLAGS) -I. -Iexamples examples/bench_hpp.cpp $(B)/ravac.o -lpthread -o $@

$(B)/bench-memory: examples/bench_memory.cpp examples/mesh_io.h $(B)/ravac.o
	$(CXX) -std=c++17 $(WARN) $(CXXFLAGS) -I. -Iexamples examples/bench_memory.cpp $(B)/ravac.o -lpthread -o $@

$(B)/ravac-bench: examples/ravac_bench.cpp examples/mesh_io.h $(B)/ravac.o
	$(CXX) -std=c++17 $(WARN) $(CXXFLAGS) -I. -Iexamples examples/ravac_bench.cpp $(B)/ravac.o -lpthread -o $@

# The header as C99/C11 and C++11/C++17 under gcc and clang, once with RAVAC_STATIC,
# once declarations only, once under the macros of windows.h.
check-compile: | $(B)
	@set -e; for cc in "$(CC)" "$(CLANG)"; do for std in c99 c11; do \
	  echo "compile $$cc -std=$$std"; \
	  $$cc -std=$$std $(WARN) -I. -c ravac.c -o $(B)/check.o; done; done; \
	for cxx in "$(CXX)" "$(CLANGXX)"; do for std in c++11 c++17; do \
	  echo "compile $$cxx -std=$$std"; \
	  $$cxx -x c++ -std=$$std $(WARN) -I. -c ravac.c -o $(B)/check.o; \
	  $$cxx -x c++ -std=$$std $(WARN) -I. -c tests/check_declarations.cpp -o $(B)/check.o; done; \
	  echo "compile $$cxx ravac.hpp -std=c++17"; \
	  echo "#include \"ravac.hpp\"" | $$cxx -x c++ -std=c++17 $(WARN) -I. -fsyntax-only -; done; \
	echo "compile with the macros of windows.h (near, far, small, min, max)"; \
	$(CC) -std=c99 $(WARN) -I. -c tests/check_windows_macros.c -o $(B)/check.o; \
	$(CXX) -x c++ -std=c++17 $(WARN) -I. -c tests/check_windows_macros.c -o $(B)/check.o; \
	echo "compile RAVAC_STATIC"; \
	$(CC) -std=c99 $(WARN) -I. tests/check_static.c -lm -o $(B)/check-static && $(B)/check-static; \
	echo "plain C (RAVAC__SSE2=0) against the default build: the same fields, extremities and assignments"; \
	$(CC) -std=c99 $(WARN) -O2 -I. tests/check_sse.c -lm -o $(B)/check-sse; \
	$(CC) -std=c99 $(WARN) -O2 -DRAVAC__SSE2=0 -I. tests/check_sse.c -lm -o $(B)/check-plain; \
	a=$$($(B)/check-sse); b=$$($(B)/check-plain); echo "  $$a"; test "$$a" = "$$b"; \
	rm -f $(B)/check.o

# ThreadSanitizer: matches sharing shapes across threads, parallel_for on real threads
TSAN = -fsanitize=thread -fno-omit-frame-pointer
$(B)/check-threads: tests/check_threads.cpp tests/test_util.cpp $(TEST_HDR) ravac.c $(HEADER) | $(B)
	$(CC) -std=c99 $(WARN) -O1 -g $(TSAN) -I. -c ravac.c -o $(B)/ravac-tsan.o
	$(CXX) -std=c++17 $(WARN) -O1 -g $(TSAN) -DDOCTEST_CONFIG_DISABLE -I. -Iexamples \
	  tests/check_threads.cpp tests/test_util.cpp $(B)/ravac-tsan.o -lpthread -o $@
tsan: $(B)/check-threads
	TSAN_OPTIONS=halt_on_error=1 $(B)/check-threads

# The sanitized run leaves out the test suite "heavy": accuracy checks on large corpus pairs
# (hi-res TOSCA, renumbered SCAPE) that run the same code as the other corpus cases, and took
# about 6 of the run's 11 minutes under ASan on a busy 2-core machine. The plain doctest suite
# runs them. SANITIZE_ALL=1 runs them here too.
SANITIZE_EXCLUDE = $(if $(SANITIZE_ALL),,--test-suite-exclude=heavy)
sanitize: $(B)/ravac-tests-asan
	@$(if $(SANITIZE_ALL),,echo 'sanitized run: the test suite "heavy" (large corpus pairs) runs in the plain suite only')
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 $(B)/ravac-tests-asan $(SANITIZE_EXCLUDE)

# Every check; the last line is "N passed, N failed" for CI.
test: all $(B)/ravac-tests-asan
	@sh tests/run_checks.sh \
	  "compile matrix (gcc, clang; C99, C11, C++11, C++17; RAVAC_STATIC)=$(MAKE) --no-print-directory check-compile" \
	  "doctest suite=$(B)/ravac-tests" \
	  "doctest suite under ASan+UBSan=$(MAKE) --no-print-directory sanitize" \
	  "ThreadSanitizer: shared shapes, threaded parallel_for=$(MAKE) --no-print-directory tsan" \
	  "minimal example=$(B)/minimal" \
	  "command-line tool=sh tests/test_cli.sh $(B)/ravac-match" \
	  "evaluation harness (--crop, --renumber)=sh tests/test_bench.sh $(B)" \
	  "shared library exports only ravac_ symbols=sh tests/check_symbols.sh $(B)/libravac.so" \
	  "Python binding through libravac.so=sh tests/test_python.sh $(B)" \
	  "fuzzing, a bounded run (libFuzzer, ASan, UBSan)=$(MAKE) --no-print-directory fuzz FUZZ_SECONDS=90" \
	  "install: CMake find_package and pkg-config consumers=sh tests/check_install.sh" \
	  "main job (demo pair)=$(MAKE) --no-print-directory demo"

clean:
	rm -rf $(B)
