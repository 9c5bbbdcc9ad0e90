# absim - braking in a turn with and without ABS.
# make            build ./absim
# make run        the default preset: dashboard on a terminal, else headless
# make check      every test (unit, behaviour, CLI, dashboard under tmux)
# make check-sanitize   the unit and behaviour tests under ASan + UBSan
# make fuzz       libFuzzer (clang) on the preset loader and the CSV reader,
#                 FUZZ_TIME seconds each (default 60)
# make bench      speed of the thesis presets (not a test)
# make install    honours PREFIX and DESTDIR

PREFIX   ?= /usr/local
BINDIR   ?= $(PREFIX)/bin
DATADIR  ?= $(PREFIX)/share/absim
MANDIR   ?= $(PREFIX)/share/man
PKG_CONFIG ?= pkg-config

CC       ?= cc
CFLAGS   ?= -O2 -g
WARNINGS  = -Wall -Wextra -Werror -Wshadow -Wmissing-prototypes -Wstrict-prototypes \
            -Wpointer-arith -Wformat=2 -Wundef
CURSES_CFLAGS := $(shell $(PKG_CONFIG) --cflags ncursesw 2>/dev/null || echo -D_DEFAULT_SOURCE -D_XOPEN_SOURCE=600)
CURSES_LIBS   := $(shell $(PKG_CONFIG) --libs ncursesw 2>/dev/null || echo -lncursesw -ltinfo)
LAPACKE_LIBS  := $(shell $(PKG_CONFIG) --libs lapacke 2>/dev/null || echo -llapacke) -llapack
INIH_LIBS     := $(shell $(PKG_CONFIG) --libs inih 2>/dev/null || echo -linih)
CMOCKA_LIBS   := $(shell $(PKG_CONFIG) --libs cmocka 2>/dev/null || echo -lcmocka)
# SUNDIALS 6.4 on Debian 12 installs no .pc file.
SUNDIALS_LIBS ?= -lsundials_ida -lsundials_nvecserial -lsundials_sunmatrixdense \
                 -lsundials_sunlinsoldense

ABSIM_CPPFLAGS = -std=c11 -Iinclude $(CURSES_CFLAGS) -DABSIM_PRESET_DIR='"$(DATADIR)/presets"' \
                 -DABSIM_VERSION='"$(VERSION)"'
VERSION  = 1.0.0
LIBS     = $(SUNDIALS_LIBS) $(LAPACKE_LIBS) $(INIH_LIBS) $(CURSES_LIBS) -lm

BUILD   ?= build
BENCH_REPS ?= 10
SRC      = $(wildcard src/*.c)
CORE_SRC = $(filter-out src/main.c,$(SRC))
CORE_OBJ = $(CORE_SRC:src/%.c=$(BUILD)/%.o)
TEST_SRC = $(wildcard tests/test_*.c)
# The fuzz harnesses of tests/fuzz/, replayed on their corpus by make check
# (tests/fuzz/replay.c's main, no clang needed) as build/test_fuzz_NAME.
FUZZ_NAMES = preset csv
FUZZ_TIME ?= 60
TEST_BIN = $(TEST_SRC:tests/%.c=$(BUILD)/%) $(FUZZ_NAMES:%=$(BUILD)/test_fuzz_%)
TEST_COMMON = $(BUILD)/testutil.o

.PHONY: all run check check-unit check-sanitize fuzz bench install uninstall clean

all: absim

absim: $(BUILD)/absim
	cp $< $@

$(BUILD)/absim: $(BUILD)/main.o $(BUILD)/libabsim.a
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $^ $(LIBS)

$(BUILD)/libabsim.a: $(CORE_OBJ)
	rm -f $@
	$(AR) rcs $@ $^

$(BUILD)/%.o: src/%.c | $(BUILD)
	$(CC) $(ABSIM_CPPFLAGS) $(CPPFLAGS) $(WARNINGS) $(CFLAGS) -MMD -MP -c -o $@ $<

$(BUILD)/testutil.o: tests/testutil.c | $(BUILD)
	$(CC) $(ABSIM_CPPFLAGS) $(CPPFLAGS) $(WARNINGS) $(CFLAGS) -MMD -MP -c -o $@ $<

$(BUILD)/test_%: tests/test_%.c $(TEST_COMMON) $(BUILD)/libabsim.a
	$(CC) $(ABSIM_CPPFLAGS) $(CPPFLAGS) $(WARNINGS) -Wno-missing-prototypes $(CFLAGS) -MMD -MP \
	  -o $@ $< $(TEST_COMMON) $(BUILD)/libabsim.a $(LDFLAGS) $(CMOCKA_LIBS) $(LIBS)

$(BUILD)/test_fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/replay.c $(BUILD)/libabsim.a
	$(CC) $(ABSIM_CPPFLAGS) $(CPPFLAGS) $(WARNINGS) $(CFLAGS) -DREPLAY_NAME='"$*"' \
	  -o $@ tests/fuzz/fuzz_$*.c tests/fuzz/replay.c $(BUILD)/libabsim.a $(LDFLAGS) $(LIBS)

$(BUILD):
	mkdir -p $(BUILD)

# The main job on the default preset: the live dashboard when there is a
# terminal, else the headless run.
run: absim
	@if [ -t 0 ] && [ -t 1 ]; then ./absim tui default; else ./absim run default; fi

# The whole suite: unit and behaviour tests, then the CLI and dashboard
# tests that drive ./absim.  tests/run prints one closing summary line.
check: absim $(TEST_BIN)
	@sh tests/run $(BUILD) ./absim

check-unit: $(TEST_BIN)
	@sh tests/run $(BUILD)

# float-cast-overflow is not in GCC's "undefined" group; it catches an
# out-of-range double-to-integer conversion (issue 8 finding 2).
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
fuzz:
	$(MAKE) BUILD=build-fuzz CC=clang WARNINGS='-Wall -Wextra' CFLAGS='-O1 -g -fsanitize=$(FUZZ_SAN) -fno-omit-frame-pointer -fno-sanitize-recover=all' \
	  build-fuzz/libabsim.a
	@set -e; for n in $(FUZZ_NAMES); do \
	  clang $(ABSIM_CPPFLAGS) $(CPPFLAGS) -O1 -g -fsanitize=fuzzer,address,undefined,float-cast-overflow \
	    -fno-sanitize-recover=all -o build-fuzz/fuzz_$$n tests/fuzz/fuzz_$$n.c build-fuzz/libabsim.a $(LIBS); \
	  mkdir -p build-fuzz/corpus-$$n; \
	  echo "fuzz: $$n for $(FUZZ_TIME) s"; \
	  build-fuzz/fuzz_$$n -max_total_time=$(FUZZ_TIME) -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
	    -print_final_stats=1 -artifact_prefix=build-fuzz/ build-fuzz/corpus-$$n tests/fuzz/corpus/$$n \
	    2>build-fuzz/fuzz_$$n.log || { tail -40 build-fuzz/fuzz_$$n.log; exit 1; }; \
	  grep -E 'stat::number_of_executed_units|Done' build-fuzz/fuzz_$$n.log | sed "s/^/fuzz: $$n: /"; \
	done

$(BUILD)/bench: bench/bench.c $(BUILD)/libabsim.a
	$(CC) $(ABSIM_CPPFLAGS) $(CPPFLAGS) $(WARNINGS) $(CFLAGS) -o $@ $< $(BUILD)/libabsim.a $(LDFLAGS) $(LIBS)

bench: $(BUILD)/bench
	@$(BUILD)/bench $(BENCH_REPS)

install: absim
	install -d $(DESTDIR)$(BINDIR) $(DESTDIR)$(DATADIR)/presets $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(MANDIR)/man5
	install -m 755 absim $(DESTDIR)$(BINDIR)/absim
	install -m 644 presets/*.ini $(DESTDIR)$(DATADIR)/presets/
	install -m 644 man/absim.1 $(DESTDIR)$(MANDIR)/man1/absim.1
	install -m 644 man/absim-preset.5 $(DESTDIR)$(MANDIR)/man5/absim-preset.5

uninstall:
	rm -f $(DESTDIR)$(BINDIR)/absim $(DESTDIR)$(MANDIR)/man1/absim.1 $(DESTDIR)$(MANDIR)/man5/absim-preset.5
	rm -rf $(DESTDIR)$(DATADIR)

clean:
	rm -rf build build-san build-fuzz absim

-include $(wildcard $(BUILD)/*.d)
