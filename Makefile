# absim - braking in a turn with and without ABS.
# make            build ./absim
# make run        the default preset: dashboard on a terminal, else headless
# make check      every test (unit, behaviour, CLI, dashboard under tmux)
# make check-sanitize   the unit and behaviour tests under ASan + UBSan
# make bench      speed of the thesis presets (not a test)
# make bench-sweep   the 1020-case reference sweep, in-process and per process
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
TEST_BIN = $(TEST_SRC:tests/%.c=$(BUILD)/%)
TEST_COMMON = $(BUILD)/testutil.o

.PHONY: all run check check-unit check-sanitize bench bench-sweep install uninstall clean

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

check-sanitize:
	$(MAKE) BUILD=build-san CFLAGS='-O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all' \
	  LDFLAGS='-fsanitize=address,undefined' build-san/absim $(TEST_SRC:tests/%.c=build-san/%)
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  sh tests/run build-san build-san/absim

$(BUILD)/bench: bench/bench.c $(BUILD)/libabsim.a
	$(CC) $(ABSIM_CPPFLAGS) $(CPPFLAGS) $(WARNINGS) $(CFLAGS) -o $@ $< $(BUILD)/libabsim.a $(LDFLAGS) $(LIBS)

bench: $(BUILD)/bench
	@$(BUILD)/bench $(BENCH_REPS)

bench-sweep: absim
	@sh bench/sweep.sh ./absim $(BENCH_JOBS)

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
	rm -rf build build-san absim

-include $(wildcard $(BUILD)/*.d)
