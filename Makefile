# durer -- top-level build.  `make` builds the libraries, `make check` installs
# what is missing (as root) and runs every test.  Suites beyond the core add
# themselves through mk/*.mk: they append to CHECK_SUITES and DEB_PACKAGES.

CC      ?= cc
AR      ?= ar
PREFIX  ?= /usr/local
DESTDIR ?=
THREADS ?= 1
OPT     ?= -O2
BUILD   ?= build

WARN      = -std=c99 -pedantic -Wall -Wextra -Werror
CPPFLAGS_LIB = -Ilib/include -Ilib/src -D_POSIX_C_SOURCE=200809L -DDURER_THREADS=$(THREADS)
# Floating point as written, for the same bits on every machine (tests/cross/):
# no contraction, since an FMA rounds a*b+c once where the source rounds
# twice (GCC contracts by default outside ISO mode, clang within
# expressions, on arm64, s390x, x86 with FMA); and with GCC on s390x, float
# arithmetic in float, not double (lib/src/ray.h refuses excess precision).
FP_FLAGS    := -ffp-contract=off $(if $(findstring s390,$(shell $(CC) -dumpmachine 2>/dev/null)),-fexcess-precision=fast)
CFLAGS_LIB   = $(WARN) $(OPT) -g -fPIC -fvisibility=hidden -DDURER_BUILD $(FP_FLAGS) $(EXTRA_CFLAGS)
LIBS_CORE    = -lm $(if $(filter 1,$(THREADS)),-lpthread,)

include lib/features.mk
LIB_SRC  := $(filter-out $(FEATURES_OUT_SRC),$(sort $(wildcard lib/src/*.c lib/src/*/*.c lib/src/*/*/*.c)))
LIB_OBJ  := $(LIB_SRC:%.c=$(BUILD)/obj/%.o)
LIB_A    := $(BUILD)/lib/libdurer.a
LIB_SO   := $(BUILD)/lib/libdurer.so

# Unit tests: tests/unit/test_*.c, one binary each, linked statically.
# _FILE_OFFSET_BITS=64: on a 32-bit machine readdir fails (EOVERFLOW) on a
# file system with 64-bit inode numbers, and test_course_scenes found no scene.
UNIT_SRC := $(sort $(wildcard tests/unit/test_*.c))
UNIT_BIN := $(UNIT_SRC:tests/unit/%.c=$(BUILD)/tests/unit/%)
TEST_CPPFLAGS = -Ilib/include -Itests/unit -Ilib/src -D_POSIX_C_SOURCE=200809L -D_FILE_OFFSET_BITS=64 -DDURER_SOURCE_DIR='"$(CURDIR)"' \
                -DDURER_BUILD_DIR='"$(abspath $(BUILD))"'
TEST_CFLAGS   = -std=c99 -Wall -Wextra -Werror $(OPT) -g $(FP_FLAGS) $(EXTRA_CFLAGS)
TEST_LIBS     = -lcmocka -lm -lpthread
# The unit tests' compiler: the library's unless told (make cross builds
# tcc's library but compiles the tests with gcc: tests/cross/README.md).
TEST_CC      ?= $(CC)

# The embedded build (no pthreads) runs the unit suite once more.
CHECK_SUITES := 'sh tools/check-embedded "$(MAKE)" $(BUILD)'
DEB_PACKAGES := libcmocka-dev pkg-config

.PHONY: all lib test check deps install clean demo
all: lib

lib: $(LIB_A) $(LIB_SO)

# -MMD -MP: each object lists the headers it includes (build/obj/**/*.d), so
# a header edit rebuilds what uses it and nothing more.
DEPFLAGS = -MMD -MP
$(BUILD)/obj/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS_LIB) $(CFLAGS_LIB) $(DEPFLAGS) -c $< -o $@

$(LIB_A): $(LIB_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@
	$(AR) rcs $@ $^

$(LIB_SO): $(LIB_OBJ)
	@mkdir -p $(dir $@)
	$(CC) -shared -Wl,-soname,libdurer.so.0 -o $@ $^ $(LIBS_CORE) $(EXTRA_LDFLAGS)

$(BUILD)/tests/unit/%: tests/unit/%.c $(LIB_A)
	@mkdir -p $(dir $@)
	$(TEST_CC) $(TEST_CPPFLAGS) $(TEST_CFLAGS) $(DEPFLAGS) $< -o $@ $(LIB_A) $(TEST_LIBS) $(EXTRA_LDFLAGS)

# Every suite prints cmocka's summary; tools/run-tests adds them all up.
test: $(UNIT_BIN)
	@sh tools/run-tests $(UNIT_BIN)

deps:
	@sh tools/ensure-packages $(sort $(DEB_PACKAGES))

install: lib
	install -d $(DESTDIR)$(PREFIX)/include $(DESTDIR)$(PREFIX)/lib/pkgconfig
	install -m 644 lib/include/durer.h $(DESTDIR)$(PREFIX)/include/durer.h
	install -m 644 $(LIB_A) $(DESTDIR)$(PREFIX)/lib/libdurer.a
	install -m 755 $(LIB_SO) $(DESTDIR)$(PREFIX)/lib/libdurer.so.0
	ln -sf libdurer.so.0 $(DESTDIR)$(PREFIX)/lib/libdurer.so
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@VERSION@|0.1.0|g' -e 's|@LIBS@|$(LIBS_CORE)|g' \
	    tools/durer.pc.in > $(DESTDIR)$(PREFIX)/lib/pkgconfig/durer.pc
	@sh tools/install-ldconfig "$(PREFIX)" "$(DESTDIR)"

clean:
	rm -rf $(BUILD)

-include $(sort $(wildcard mk/*.mk))
-include $(LIB_OBJ:.o=.d) $(UNIT_BIN:=.d)

# `make check`: install what is missing, then every suite, then one total.
check: deps
	@$(MAKE) --no-print-directory check-run

.PHONY: check-run
check-run: $(UNIT_BIN) $(CHECK_PREREQS)
	@sh tools/run-tests $(UNIT_BIN) $(CHECK_SUITES)
