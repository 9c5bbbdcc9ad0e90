# absim - braking in a turn with and without ABS.
# make            build ./absim
# make run        the default preset: dashboard on a terminal, else headless
# make check      every test (unit, behaviour, CLI, dashboard under tmux),
#                 TESTS_JOBS at once (default: the online CPUs)
# make check-sanitize   the unit and behaviour tests under ASan + UBSan
# make check-fixed-step the unit and behaviour tests with fixed_step for IDA
# make fuzz       libFuzzer (clang) on the preset loader and the CSV reader,
#                 FUZZ_TIME seconds each (default 60)
# make bench      speed of the thesis presets (not a test)
# make bench-agreement  fixed_step against IDA (bench/agreement, not a test)
# make bench-callgrind  instruction counts of whole runs (valgrind)
# make bench-sweep   the 1020-case reference sweep, in-process and per process;
#                 the 1000-case fig3-7-abs sweep with each integrator
# make bench-merge   peak memory of sweep --merge on 10^6 rows (not a test)
# make bench-abs  the ABS modes side by side (fixed, variable, adaptive; true
#                 and estimated reference; scripts/bench-abs, needs jq)
# make install    honours PREFIX, DESTDIR and the directories below
# make uninstall  removes exactly the files install put there
# make WERROR=1   warnings are errors (CI: .ci/run, or CI=true in the
#                 environment); a user's plain make only warns

# The GNU directory variables: DATADIR is the share root (/usr/share), the
# presets go to $(DATADIR)/absim/presets; the library to LIBDIR, its
# headers to INCLUDEDIR/absim, absim.pc and absim-controller.pc to
# PKGCONFIGDIR.  No directory is compiled in: the program and the library
# find the presets relative to their own location (BINDIR/../share,
# LIBDIR/../share, LIBDIR/../../share for a multiarch LIBDIR), so a
# DESTDIR-staged or relocated tree finds its presets and installing to
# another PREFIX rebuilds nothing.  DATADIR is therefore BINDIR/../share.
PREFIX   ?= /usr/local
BINDIR   ?= $(PREFIX)/bin
DATADIR  ?= $(PREFIX)/share
PRESETDIR ?= $(DATADIR)/absim/presets
MANDIR   ?= $(DATADIR)/man
LIBDIR   ?= $(PREFIX)/lib
INCLUDEDIR ?= $(PREFIX)/include
PKGCONFIGDIR ?= $(LIBDIR)/pkgconfig
BASHCOMPDIR ?= $(DATADIR)/bash-completion/completions
PKG_CONFIG ?= pkg-config
INSTALL  ?= install

CC       ?= cc
CFLAGS   ?= -O2 -g
ifneq ($(filter-out 0 false no,$(CI)),)
WERROR   ?= 1
endif
WARNINGS  = -Wall -Wextra -Wshadow -Wmissing-prototypes -Wstrict-prototypes \
            -Wpointer-arith -Wformat=2 -Wundef $(if $(filter 1,$(WERROR)),-Werror)
CURSES_CFLAGS := $(shell $(PKG_CONFIG) --cflags ncursesw 2>/dev/null || echo -D_DEFAULT_SOURCE -D_XOPEN_SOURCE=600)
CURSES_LIBS   := $(shell $(PKG_CONFIG) --libs ncursesw 2>/dev/null || echo -lncursesw -ltinfo)
# LAPACK(E) and libinih are linked from Debian's static archives where they
# are installed (liblapacke-dev, liblapack-dev, libblas-dev, libinih-dev ship
# them): the shared liblapacke and liblapack alone carry 4,100 of the 5,150
# symbol relocations that the dynamic loader resolves at every start, and
# absim needs only dgeev of them (doc/performance.md: process start 4.5 M to
# 0.7 M instructions).  The Fortran runtime stays shared (libgfortran.so.5,
# which liblapack3 needs anyway: no gfortran package is needed).
# STATIC_DEPS=0, or setting LAPACKE_LIBS or INIH_LIBS, links the shared ones.
STATIC_DEPS ?= 1
found_all    = $(if $(filter 1,$(STATIC_DEPS)),$(abspath $(filter /%,$(foreach f,$(1),$(shell $(CC) -print-file-name=$(f))))))
LAPACK_A    := $(call found_all,liblapacke.a liblapack.a libblas.a libgfortran.so.5)
INIH_A      := $(call found_all,libinih.a)
ifeq ($(origin LAPACKE_LIBS),undefined)
LAPACKE_LIBS := $(if $(filter 4,$(words $(LAPACK_A))),$(LAPACK_A),$(shell $(PKG_CONFIG) --libs lapacke 2>/dev/null || echo -llapacke) -llapack)
endif
ifeq ($(origin INIH_LIBS),undefined)
INIH_LIBS    := $(or $(INIH_A),$(shell $(PKG_CONFIG) --libs inih 2>/dev/null || echo -linih))
endif
CMOCKA_LIBS   := $(shell $(PKG_CONFIG) --libs cmocka 2>/dev/null || echo -lcmocka)
# SUNDIALS: Debian 12's libsundials is compiled at -O0 (doc/build.md,
# "SUNDIALS").  When scripts/install-deps has fetched Debian's source into
# deps/sundials-src, make builds IDA, the serial N_Vector and the dense
# matrix and linear solver from it once (-O2, static, PIC) into
# deps/sundials, which make clean and the sanitizer build reuse and only
# make distclean removes.  Without the source it links the system's
# libraries (6.4 installs no .pc file) and says so.  Setting SUNDIALS_LIBS
# on the command line links another installation.
SUNDIALS_SRC    = deps/sundials-src
SUNDIALS_BUILD  = deps/sundials-build
SUNDIALS_PREFIX = deps/sundials
SUNDIALS_NAMES  = sundials_ida sundials_nvecserial sundials_sunmatrixdense sundials_sunlinsoldense
ifeq ($(origin SUNDIALS_LIBS),undefined)
ifneq ($(wildcard $(SUNDIALS_SRC)/CMakeLists.txt),)
SUNDIALS_STAMP    = $(SUNDIALS_PREFIX)/BUILD-INFO
SUNDIALS_CPPFLAGS = -I$(SUNDIALS_PREFIX)/include
SUNDIALS_LIBS     = $(SUNDIALS_NAMES:%=$(SUNDIALS_PREFIX)/lib/lib%.a)
SUNDIALS_DESC     = $(shell cat $(SUNDIALS_STAMP) 2>/dev/null)
else
SUNDIALS_LIBS     = $(SUNDIALS_NAMES:%=-l%)
SUNDIALS_DESC     = SUNDIALS system libraries (Debian 12 libsundials-dev, -O0)
ifeq ($(MAKELEVEL),0)
$(info absim: no SUNDIALS source in $(SUNDIALS_SRC) (run scripts/install-deps): linking the system's -O0 libsundials)
endif
endif
else
SUNDIALS_DESC     = SUNDIALS from SUNDIALS_LIBS=$(SUNDIALS_LIBS)
endif

# POSIX.1-2008 for every file; curses' own flags only for the dashboard's.
ABSIM_CPPFLAGS = -std=c11 -D_POSIX_C_SOURCE=200809L -Iinclude -I$(BUILD) $(SUNDIALS_CPPFLAGS)
# The release number (NEWS.md's newest entry; its tag is vRELEASE) and the
# version every output carries: scripts/version (a tarball's VERSION file,
# else git describe, else the release number).
RELEASE  = 1.0.0
VERSION := $(shell sh scripts/version $(RELEASE))
LIBS     = $(SUNDIALS_LIBS) $(LAPACKE_LIBS) $(INIH_LIBS) $(CURSES_LIBS) -lm

BUILD   ?= build
# The shared library's ABI number (its SONAME libabsim.so.1): it changes
# only when a public function changes or goes; additions keep it.
SOVERSION = 1
LIB_CFLAGS = -fPIC -fvisibility=hidden
SO_LIBS  = $(SUNDIALS_LIBS) $(shell $(PKG_CONFIG) --libs lapacke 2>/dev/null || echo -llapacke) \
           -llapack $(shell $(PKG_CONFIG) --libs inih 2>/dev/null || echo -linih) -lm
BENCH_REPS ?= 10
SRC      = $(wildcard src/*.c)
CORE_SRC = $(filter-out src/main.c,$(SRC))
CORE_OBJ = $(CORE_SRC:src/%.c=$(BUILD)/%.o)
# The front ends, in the static archive (the program and the tests) but
# not in the shared library.
FRONT_SRC = src/cli.c $(wildcard src/cmd_*.c src/tui*.c src/sweep*.c src/plot*.c) src/replay.c \
            src/design.c src/runtable.c src/pool.c src/opts.c src/termq.c $(wildcard src/proc*.c) \
            src/cleanup.c src/outfile.c
LIB_OBJ  = $(filter-out $(FRONT_SRC:src/%.c=$(BUILD)/%.o),$(CORE_OBJ))
TEST_SRC = $(wildcard tests/test_*.c)
# The fuzz harnesses of tests/fuzz/, replayed on their corpus by make check
# (tests/fuzz/replay.c's main, no clang needed) as build/test_fuzz_NAME.
FUZZ_NAMES = preset csv cases shard journal
FUZZ_TIME ?= 60
TEST_BIN = $(TEST_SRC:tests/%.c=$(BUILD)/%) $(FUZZ_NAMES:%=$(BUILD)/test_fuzz_%)
TEST_COMMON = $(BUILD)/testutil.o

.PHONY: dist distcheck all examples run check check-unit check-sanitize check-fixed-step fuzz bench bench-agreement bench-callgrind bench-sweep bench-merge bench-abs bench-tui install uninstall \
        clean \
        distclean FORCE
.DEFAULT_GOAL := all

# Stamps: a file whose content is a set of settings, rewritten only when
# they change, so that objects built with other flags or another install
# directory are rebuilt, not reused.
define stamp
	@printf '%s\n' $(2) > $(1).tmp
	@if cmp -s $(1).tmp $(1); then rm -f $(1).tmp; else mv $(1).tmp $(1); fi
endef
FORCE:
$(BUILD)/flags.stamp: FORCE | $(BUILD)
	$(call stamp,$@,'$(CC)' '$(CFLAGS)' '$(CPPFLAGS)' '$(WARNINGS)' '$(LDFLAGS)' '$(CURSES_CFLAGS)' '$(LIBS)')
$(BUILD)/paths.stamp: FORCE | $(BUILD)
	$(call stamp,$@,'$(VERSION)')

all: absim $(BUILD)/libabsim.so examples

# The example controller plugins (examples/controllers/, absim-controller(3)):
# each built against include/absim/controller.h alone, as a user builds one.
EXAMPLES = $(patsubst examples/controllers/%.c,$(BUILD)/controllers/%.so,\
             $(wildcard examples/controllers/*.c))
examples: $(EXAMPLES)
$(BUILD)/controllers/%.so: examples/controllers/%.c examples/controllers/thesis-fixed.c \
                           include/absim/controller.h
	@mkdir -p $(@D)
	$(CC) -std=c11 -shared -fPIC $(WARNINGS) $(CFLAGS) -Iinclude -o $@ $< -lm

# the snapshot test runs the threshold example (found beside it)
$(BUILD)/test_plugin_snapshot: $(BUILD)/controllers/threshold.so

# copied beside, then renamed: a running ./absim (a dashboard, a bench)
# keeps its file and never makes the build fail with "Text file busy"
absim: $(BUILD)/absim
	cp $< $@.tmp && mv -f $@.tmp $@

$(BUILD)/absim: $(BUILD)/main.o $(BUILD)/libabsim.a $(SUNDIALS_STAMP)
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $(filter-out $(SUNDIALS_STAMP),$^) $(LIBS)

# Built once; make clean keeps it (the sanitizer build links the same
# libraries, as it links the system's).
$(SUNDIALS_PREFIX)/BUILD-INFO: $(SUNDIALS_SRC)/CMakeLists.txt scripts/build-sundials
	sh scripts/build-sundials $(SUNDIALS_SRC) $(SUNDIALS_BUILD) $(SUNDIALS_PREFIX)

# Which SUNDIALS is linked, for absim --version and make bench; rewritten
# only when it changes.
$(BUILD)/sundials_build.h: FORCE $(SUNDIALS_STAMP) | $(BUILD)
	@printf '#define ABSIM_SUNDIALS_BUILD "%s"\n' '$(subst ','\'',$(subst ",\",$(SUNDIALS_DESC)))' >$@.tmp
	@if cmp -s $@.tmp $@; then rm -f $@.tmp; else mv $@.tmp $@; fi

FORCE:

$(BUILD)/libabsim.a: $(CORE_OBJ)
	rm -f $@
	$(AR) rcs $@ $^

# libabsim.so.1: the objects of the run pipeline and the model (no front
# end: LIB_OBJ), every symbol hidden but the public API of absim/absim.h
# (-fvisibility=hidden on every object, src/libabsim.map names absim_*).
# SUNDIALS is linked in from its static PIC build (deps/sundials) when
# make built one, the other libraries shared: Debian's static LAPACK and
# libinih archives are not PIC.
$(BUILD)/libabsim.so.$(SOVERSION): $(LIB_OBJ) src/libabsim.map $(SUNDIALS_STAMP)
	$(CC) -shared -Wl,-soname,libabsim.so.$(SOVERSION) -Wl,--version-script=src/libabsim.map \
	  -Wl,--no-undefined $(CFLAGS) $(LDFLAGS) -o $@ $(LIB_OBJ) $(SO_LIBS)
$(BUILD)/libabsim.so: $(BUILD)/libabsim.so.$(SOVERSION)
	ln -sf libabsim.so.$(SOVERSION) $@
# The installed static twin: the same objects as the shared library (the
# build's own libabsim.a also holds the front ends, for ./absim and the
# tests).
$(BUILD)/libabsim-pub.a: $(LIB_OBJ)
	rm -f $@
	$(AR) rcs $@ $^

$(BUILD)/%.o: src/%.c $(BUILD)/flags.stamp | $(BUILD) $(SUNDIALS_STAMP)
	$(CC) $(ABSIM_CPPFLAGS) $(OBJ_CPPFLAGS) $(CPPFLAGS) $(WARNINGS) $(LIB_CFLAGS) $(CFLAGS) -MMD -MP -c -o $@ $<

$(BUILD)/tui.o $(BUILD)/tui_app.o $(BUILD)/tui_lesson.o $(BUILD)/tui_view.o $(BUILD)/tui_replay.o: OBJ_CPPFLAGS = $(CURSES_CFLAGS)
$(BUILD)/tui_paint.o $(BUILD)/tui_single.o $(BUILD)/tui_strip.o $(BUILD)/tui_result.o: OBJ_CPPFLAGS = $(CURSES_CFLAGS)
$(BUILD)/tui_focus.o $(BUILD)/tui_bview.o $(BUILD)/tui_compare.o: OBJ_CPPFLAGS = $(CURSES_CFLAGS)
$(BUILD)/tui_clock.o $(BUILD)/tui_keys.o $(BUILD)/tui_export.o: OBJ_CPPFLAGS = $(CURSES_CFLAGS)
$(BUILD)/main.o $(BUILD)/cmd_sweep.o $(BUILD)/proc_iso7975.o $(BUILD)/libabsim.o: OBJ_CPPFLAGS = -DABSIM_VERSION='"$(VERSION)"'
$(BUILD)/main.o $(BUILD)/cmd_sweep.o $(BUILD)/proc_iso7975.o $(BUILD)/libabsim.o: $(BUILD)/paths.stamp
$(BUILD)/main.o: $(BUILD)/sundials_build.h

$(BUILD)/testutil.o: tests/testutil.c $(BUILD)/flags.stamp | $(BUILD)
	$(CC) $(ABSIM_CPPFLAGS) $(CPPFLAGS) $(WARNINGS) $(CFLAGS) -MMD -MP -c -o $@ $<

$(BUILD)/test_%: tests/test_%.c $(TEST_COMMON) $(BUILD)/libabsim.a $(BUILD)/flags.stamp | $(SUNDIALS_STAMP)
	$(CC) $(ABSIM_CPPFLAGS) $(CPPFLAGS) $(WARNINGS) -Wno-missing-prototypes $(CFLAGS) -MMD -MP \
	  -o $@ $< $(TEST_COMMON) $(BUILD)/libabsim.a $(LDFLAGS) $(CMOCKA_LIBS) $(LIBS)

$(BUILD)/test_fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/replay.c $(BUILD)/libabsim.a $(BUILD)/flags.stamp | $(SUNDIALS_STAMP)
	$(CC) $(ABSIM_CPPFLAGS) $(CPPFLAGS) $(WARNINGS) $(CFLAGS) -DREPLAY_NAME='"$*"' \
	  -o $@ tests/fuzz/fuzz_$*.c tests/fuzz/replay.c $(BUILD)/libabsim.a $(LDFLAGS) $(LIBS)

$(BUILD):
	mkdir -p $(BUILD)

# The main job on the default preset: the live dashboard when there is a
# terminal, else the headless run; also when the dashboard refuses the
# terminal (exit 2: an unknown or dumb TERM).
run: absim
	@if [ -t 0 ] && [ -t 1 ]; then ./absim tui default; rc=$$?; \
	  if [ $$rc -eq 2 ]; then ./absim run default; else exit $$rc; fi; \
	else ./absim run default; fi

# The whole suite: the unit and behaviour test programs and the CLI and
# dashboard tests that drive ./absim, TESTS_JOBS of them at once (tests/run;
# default one per online CPU, TESTS_JOBS=1 one after another).  tests/run
# prints each test's output whole as it ends and one closing summary line.
check: absim $(BUILD)/libabsim.so $(TEST_BIN) examples
	@sh tests/run $(BUILD) ./absim

check-unit: $(TEST_BIN)
	@sh tests/run $(BUILD)

# The unit and behaviour tests with fixed_step in place of IDA: a test build
# (build-fixed, -DABSIM_TEST_WHEEL: sim_new_memo runs every run that asks
# for IDA with fixed_step) and the suites that assert behaviour.  Not
# golden.sh (its reference numbers are IDA's) nor the suites that run no
# simulation (docs, man pages, completion, install, the Python and
# library packaging, the Slurm/parallel drivers).  A few checks of IDA
# itself are compiled out there (#ifdef ABSIM_TEST_WHEEL, each says why).
FIXED_STEP_SUITES = abs_ecu cli hostile options outputs plot plot_kinds plugin \
                    procedure readers road show_set sweep sweep_data tui tui_teach
check-fixed-step:
	$(MAKE) BUILD=build-fixed CPPFLAGS='$(CPPFLAGS) -DABSIM_TEST_WHEEL=WHEEL_FIXED_STEP' \
	  build-fixed/absim build-fixed/libabsim.so $(TEST_SRC:tests/%.c=build-fixed/%)
	ABSIM_SUITES='$(FIXED_STEP_SUITES:%=tests/%.sh)' sh tests/run build-fixed build-fixed/absim

# float-cast-overflow is not in GCC's "undefined" group; it catches an
# out-of-range double-to-integer conversion (a huge --dt-out or tick ratio).
SANITIZE = address,undefined,float-cast-overflow
check-sanitize:
	$(MAKE) BUILD=build-san CFLAGS='-O1 -g -fsanitize=$(SANITIZE) -fno-omit-frame-pointer -fno-sanitize-recover=all' \
	  LDFLAGS='-fsanitize=$(SANITIZE)' build-san/absim $(TEST_SRC:tests/%.c=build-san/%) \
	  $(FUZZ_NAMES:%=build-san/test_fuzz_%)
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  sh tests/run build-san build-san/absim

# libFuzzer: the library rebuilt with clang and the sanitizers, each harness
# run FUZZ_TIME seconds from the committed corpus; new inputs go to
# build-fuzz/corpus-NAME, a crash to build-fuzz/crash-* (copy it to
# tests/fuzz/crashes/NAME/ so that make check replays it).
FUZZ_SAN = fuzzer-no-link,address,undefined,float-cast-overflow
# the preset harness writes its input to a file: keep that in memory
FUZZ_TMPDIR ?= $(if $(wildcard /dev/shm),/dev/shm,$(or $(TMPDIR),/tmp))
fuzz:
	$(MAKE) BUILD=build-fuzz CC=clang WARNINGS='-Wall -Wextra' CFLAGS='-O1 -g -fsanitize=$(FUZZ_SAN) -fno-omit-frame-pointer -fno-sanitize-recover=all' \
	  build-fuzz/libabsim.a
	@set -e; for n in $(FUZZ_NAMES); do \
	  clang $(ABSIM_CPPFLAGS) $(CPPFLAGS) -O1 -g -fsanitize=fuzzer,address,undefined,float-cast-overflow \
	    -fno-sanitize-recover=all -o build-fuzz/fuzz_$$n tests/fuzz/fuzz_$$n.c build-fuzz/libabsim.a $(LIBS); \
	  mkdir -p build-fuzz/corpus-$$n; \
	  echo "fuzz: $$n for $(FUZZ_TIME) s"; \
	  TMPDIR=$(FUZZ_TMPDIR) build-fuzz/fuzz_$$n -max_total_time=$(FUZZ_TIME) -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
	    -print_final_stats=1 -artifact_prefix=build-fuzz/ build-fuzz/corpus-$$n tests/fuzz/corpus/$$n \
	    2>build-fuzz/fuzz_$$n.log || { tail -40 build-fuzz/fuzz_$$n.log; exit 1; }; \
	  grep -E 'stat::number_of_executed_units|Done' build-fuzz/fuzz_$$n.log | sed "s/^/fuzz: $$n: /"; \
	done

$(BUILD)/bench: bench/bench.c $(BUILD)/libabsim.a $(BUILD)/sundials_build.h
	$(CC) $(ABSIM_CPPFLAGS) $(CPPFLAGS) $(WARNINGS) $(CFLAGS) -o $@ $< $(BUILD)/libabsim.a $(LDFLAGS) $(LIBS)

bench: $(BUILD)/bench
	@$(BUILD)/bench $(BENCH_REPS)

# fixed_step against IDA at rtol 1e-9, the halving rule, r13h (not a test).
bench-agreement: absim
	@sh bench/agreement ./absim

# Instruction counts of whole runs (valgrind): the repeatable speed measure.
bench-callgrind: absim
	@sh bench/callgrind ./absim

bench-sweep: absim
	@sh bench/sweep.sh ./absim $(BENCH_JOBS)
	@sh bench/sweep-integrators.sh ./absim $(or $(BENCH_JOBS),2)

# The memory of a streaming --merge of 10^6 rows (peak RSS, /usr/bin/time).
bench-merge: absim
	@sh bench/merge.sh ./absim $(BENCH_MERGE_ROWS)

# The ABS modes side by side (doc/adaptive-abs.md): not a test.
bench-abs: absim
	@sh scripts/bench-abs ./absim

# The dashboard's CPU, frame time, writes and memory at 1x (tmux, strace).
bench-tui: absim
	@sh bench/tui.sh ./absim

PRESET_FILES = $(notdir $(wildcard presets/*.ini))
# The dashboard's lessons: beside the presets (absim(1) LESSONS).
LESSONDIR = $(patsubst %/,%,$(dir $(PRESETDIR)))/lessons
LESSON_FILES = $(notdir $(wildcard lessons/*.ini))

# The pkg-config files, for the directories of this install (written at
# install time: the objects do not depend on PREFIX, so installing to
# another PREFIX rebuilds nothing).
PC_SED = -e 's|@PREFIX@|$(PREFIX)|' -e 's|@LIBDIR@|$(LIBDIR)|' -e 's|@INCLUDEDIR@|$(INCLUDEDIR)|' \
         -e 's|@VERSION@|$(VERSION)|' -e 's|@SUNDIALS_PRIVATE@|$(SUNDIALS_NAMES:%=-l%)|'
LIB_HEADERS = include/absim/absim.h include/absim/controller.h

install: $(BUILD)/absim $(BUILD)/libabsim.so $(BUILD)/libabsim-pub.a
	$(INSTALL) -d $(DESTDIR)$(BINDIR) $(DESTDIR)$(PRESETDIR) $(DESTDIR)$(MANDIR)/man1 \
	  $(DESTDIR)$(MANDIR)/man5 $(DESTDIR)$(BASHCOMPDIR) $(DESTDIR)$(LIBDIR) \
	  $(DESTDIR)$(INCLUDEDIR)/absim $(DESTDIR)$(PKGCONFIGDIR)
	$(INSTALL) -m 755 $(BUILD)/absim $(DESTDIR)$(BINDIR)/absim
	$(INSTALL) -m 644 $(addprefix presets/,$(PRESET_FILES)) $(DESTDIR)$(PRESETDIR)/
	$(INSTALL) -d $(DESTDIR)$(LESSONDIR)
	$(INSTALL) -m 644 $(addprefix lessons/,$(LESSON_FILES)) $(DESTDIR)$(LESSONDIR)/
	$(INSTALL) -m 644 man/absim.1 $(DESTDIR)$(MANDIR)/man1/absim.1
	$(INSTALL) -m 644 man/absim-preset.5 $(DESTDIR)$(MANDIR)/man5/absim-preset.5
	$(INSTALL) -d $(DESTDIR)$(MANDIR)/man3
	$(INSTALL) -m 644 man/absim-controller.3 $(DESTDIR)$(MANDIR)/man3/absim-controller.3
	$(INSTALL) -m 644 completions/absim.bash $(DESTDIR)$(BASHCOMPDIR)/absim
	$(INSTALL) -m 644 $(BUILD)/libabsim.so.$(SOVERSION) $(DESTDIR)$(LIBDIR)/libabsim.so.$(SOVERSION)
	ln -sf libabsim.so.$(SOVERSION) $(DESTDIR)$(LIBDIR)/libabsim.so
	$(INSTALL) -m 644 $(BUILD)/libabsim-pub.a $(DESTDIR)$(LIBDIR)/libabsim.a
	$(INSTALL) -m 644 $(LIB_HEADERS) $(DESTDIR)$(INCLUDEDIR)/absim/
	sed $(PC_SED) pkgconfig/absim.pc.in > $(DESTDIR)$(PKGCONFIGDIR)/absim.pc
	sed $(PC_SED) pkgconfig/absim-controller.pc.in > $(DESTDIR)$(PKGCONFIGDIR)/absim-controller.pc

# Only the files install wrote; the preset directory and absim's own
# share directory go only when that leaves them empty.
uninstall:
	rm -f $(DESTDIR)$(BINDIR)/absim $(DESTDIR)$(MANDIR)/man1/absim.1 \
	  $(DESTDIR)$(MANDIR)/man5/absim-preset.5 $(DESTDIR)$(MANDIR)/man3/absim-controller.3 \
	  $(DESTDIR)$(BASHCOMPDIR)/absim
	rm -f $(addprefix $(DESTDIR)$(PRESETDIR)/,$(PRESET_FILES))
	rmdir $(DESTDIR)$(PRESETDIR) 2>/dev/null || true
	rm -f $(addprefix $(DESTDIR)$(LESSONDIR)/,$(LESSON_FILES))
	rmdir $(DESTDIR)$(LESSONDIR) 2>/dev/null || true
	rmdir $(DESTDIR)$(DATADIR)/absim 2>/dev/null || true
	rm -f $(DESTDIR)$(LIBDIR)/libabsim.so.$(SOVERSION) $(DESTDIR)$(LIBDIR)/libabsim.so \
	  $(DESTDIR)$(LIBDIR)/libabsim.a $(addprefix $(DESTDIR)$(INCLUDEDIR)/absim/,$(notdir $(LIB_HEADERS))) \
	  $(DESTDIR)$(PKGCONFIGDIR)/absim.pc $(DESTDIR)$(PKGCONFIGDIR)/absim-controller.pc
	rmdir $(DESTDIR)$(INCLUDEDIR)/absim 2>/dev/null || true

# make dist: absim-VERSION.tar.gz of the files git tracks plus a VERSION
# file (no .git, no deps/: scripts/install-deps fetches the SUNDIALS source
# in the unpacked tree as in a checkout).  make distcheck unpacks it in a
# scratch directory and runs make and make check there.
DIST = absim-$(VERSION)
dist:
	@git rev-parse --git-dir > /dev/null 2>&1 || { echo "make dist: needs a git checkout (it packs the files git tracks)" >&2; exit 2; }
	rm -rf $(BUILD)/dist && mkdir -p $(BUILD)/dist/$(DIST)
	git ls-files -z | xargs -0 cp --parents -t $(BUILD)/dist/$(DIST)
	echo '$(VERSION)' > $(BUILD)/dist/$(DIST)/VERSION
	tar -C $(BUILD)/dist --owner=0 --group=0 --numeric-owner --sort=name -czf $(DIST).tar.gz.tmp $(DIST)
	mv -f $(DIST).tar.gz.tmp $(DIST).tar.gz
	rm -rf $(BUILD)/dist
	@echo "make dist: $(DIST).tar.gz ($$(wc -c < $(DIST).tar.gz) bytes)"

distcheck: dist
	rm -rf $(BUILD)/distcheck && mkdir -p $(BUILD)/distcheck
	tar -C $(BUILD)/distcheck -xzf $(DIST).tar.gz
	@test ! -e $(BUILD)/distcheck/$(DIST)/.git
	@test "$$(cat $(BUILD)/distcheck/$(DIST)/VERSION)" = '$(VERSION)'
	$(MAKE) -C $(BUILD)/distcheck/$(DIST) -j2 SUNDIALS_LIBS='$(SUNDIALS_LIBS:deps/%=$(CURDIR)/deps/%)' SUNDIALS_CPPFLAGS='$(SUNDIALS_CPPFLAGS:-Ideps/%=-I$(CURDIR)/deps/%)' all
	$(MAKE) -C $(BUILD)/distcheck/$(DIST) SUNDIALS_LIBS='$(SUNDIALS_LIBS:deps/%=$(CURDIR)/deps/%)' SUNDIALS_CPPFLAGS='$(SUNDIALS_CPPFLAGS:-Ideps/%=-I$(CURDIR)/deps/%)' check
	@v=$$($(BUILD)/distcheck/$(DIST)/absim --version | head -n 1); test "$$v" = 'absim $(VERSION)' || { echo "distcheck: --version says '$$v'"; exit 1; }
	rm -rf $(BUILD)/distcheck
	@echo "make distcheck: $(DIST).tar.gz builds and passes make check unpacked"

clean:
	rm -rf $(BUILD) build build-san build-fuzz build-fixed absim

# Also the SUNDIALS build (the fetched source in deps/sundials-src stays:
# rm -rf deps removes it too).
distclean: clean
	rm -rf $(SUNDIALS_BUILD) $(SUNDIALS_PREFIX)

-include $(wildcard $(BUILD)/*.d)
