# mk/cli.mk -- the `durer` command (cli/) built to $(BUILD)/bin/durer, its
# tests (tests/cli/), `make demo`, and the check of the README's example.
#
# PNG and OpenEXR writers are compiled only when pkg-config finds libpng and
# OpenEXR at make time (DURER_PNG=0 / DURER_EXR=0 leave them out anyway), so
# the command builds with nothing but a C compiler and make.

CLI_WITH_PNG := $(if $(filter 0,$(DURER_PNG)),,$(shell pkg-config --exists libpng 2>/dev/null && echo 1))
CLI_WITH_EXR := $(if $(filter 0,$(DURER_EXR)),,$(shell pkg-config --exists OpenEXR 2>/dev/null && echo 1))

# Library headers are included with -isystem: -pedantic is for our code.
CLI_PNG_CFLAGS := $(if $(CLI_WITH_PNG),$(patsubst -I%,-isystem %,$(shell pkg-config --cflags libpng)))
CLI_PNG_LIBS   := $(if $(CLI_WITH_PNG),$(shell pkg-config --libs libpng))
CLI_EXR_CFLAGS := $(if $(CLI_WITH_EXR),$(patsubst -I%,-isystem %,$(shell pkg-config --cflags OpenEXR)))
CLI_EXR_LIBS   := $(if $(CLI_WITH_EXR),$(filter -L% -lOpenEXRCore%,$(shell pkg-config --libs OpenEXR)))
CLI_DEFS       := $(if $(CLI_WITH_PNG),-DDURER_HAVE_PNG) $(if $(CLI_WITH_EXR),-DDURER_HAVE_EXR)
CLI_LIBS       := $(CLI_PNG_LIBS) $(CLI_EXR_LIBS) $(LIBS_CORE)

# Objects are rebuilt when the set of formats changes (a package installed or
# removed since the last build): the features file changes only then.
CLI_FEATURES     := $(BUILD)/obj/cli/features
CLI_FEATURES_NOW := png=$(CLI_WITH_PNG) exr=$(CLI_WITH_EXR)
$(shell mkdir -p $(BUILD)/obj/cli && [ "$$(cat $(CLI_FEATURES) 2>/dev/null)" = "$(CLI_FEATURES_NOW)" ] || \
        echo "$(CLI_FEATURES_NOW)" > $(CLI_FEATURES))

CLI_OPTIONAL := cli/image_png.c cli/image_exr.c cli/image_exr_read.c
CLI_SRC := $(sort $(filter-out $(CLI_OPTIONAL),$(wildcard cli/*.c)) \
                  $(if $(CLI_WITH_PNG),cli/image_png.c) $(if $(CLI_WITH_EXR),cli/image_exr.c cli/image_exr_read.c))
CLI_OBJ := $(CLI_SRC:cli/%.c=$(BUILD)/obj/cli/%.o)
CLI_BIN := $(BUILD)/bin/durer
CLI_CFLAGS = $(WARN) $(OPT) -g -Ilib/include -D_POSIX_C_SOURCE=200809L $(CLI_DEFS) $(EXTRA_CFLAGS)

$(BUILD)/obj/cli/image_png.o: CLI_EXTRA = $(CLI_PNG_CFLAGS)
$(BUILD)/obj/cli/image_exr.o $(BUILD)/obj/cli/image_exr_read.o: CLI_EXTRA = $(CLI_EXR_CFLAGS)

$(CLI_OBJ): $(BUILD)/obj/cli/%.o: cli/%.c $(wildcard cli/*.h) lib/include/durer.h $(CLI_FEATURES)
	@mkdir -p $(dir $@)
	$(CC) $(CLI_CFLAGS) $(CLI_EXTRA) -c $< -o $@

$(CLI_BIN): $(CLI_OBJ) $(LIB_A)
	@mkdir -p $(dir $@)
	$(CC) $(OPT) -o $@ $(CLI_OBJ) $(LIB_A) $(CLI_LIBS) $(EXTRA_LDFLAGS)

# The command's objects but main, for the tests that call its writers and
# its progress bar directly.
CLI_ARCHIVE := $(BUILD)/lib/libdurer-cli.a
$(CLI_ARCHIVE): $(filter-out $(BUILD)/obj/cli/main.o,$(CLI_OBJ))
	@mkdir -p $(dir $@)
	rm -f $@
	$(AR) rcs $@ $^

.PHONY: cli install-cli
cli: $(CLI_BIN)
all: $(CLI_BIN)

# `make install` puts the command beside the library.
install: install-cli
install-cli: $(CLI_BIN)
	install -d $(DESTDIR)$(PREFIX)/bin
	install -m 755 $(CLI_BIN) $(DESTDIR)$(PREFIX)/bin/durer

# CLI tests: tests/cli/test_*.c, one cmocka binary each, sharing the other
# tests/cli/*.c (spawning the command, reading images back) and linked with
# the command's own objects (its writers, its progress bar).
CLI_TEST_SRC    := $(sort $(wildcard tests/cli/test_*.c))
CLI_TEST_HELPER := $(filter-out $(CLI_TEST_SRC),$(sort $(wildcard tests/cli/*.c)))
CLI_TEST_BIN    := $(CLI_TEST_SRC:tests/cli/%.c=$(BUILD)/tests/cli/%)

$(CLI_TEST_BIN): $(BUILD)/tests/cli/%: tests/cli/%.c $(CLI_TEST_HELPER) $(wildcard tests/cli/*.h cli/*.h) \
                 tests/unit/testutil.h $(CLI_ARCHIVE) $(LIB_A) $(CLI_FEATURES)
	@mkdir -p $(dir $@)
	$(CC) $(TEST_CPPFLAGS) -Itests/cli -Icli $(CLI_DEFS) $(CLI_PNG_CFLAGS) $(CLI_EXR_CFLAGS) $(TEST_CFLAGS) \
	    $< $(CLI_TEST_HELPER) -o $@ $(CLI_ARCHIVE) $(LIB_A) $(CLI_PNG_LIBS) $(CLI_EXR_LIBS) $(TEST_LIBS) $(EXTRA_LDFLAGS)

CHECK_PREREQS += $(CLI_BIN) $(CLI_TEST_BIN) lib
CHECK_SUITES  += $(CLI_TEST_BIN) "sh tools/check-readme-example '$(MAKE)' '$(BUILD)' '$(CC)'"
DEB_PACKAGES  += libpng-dev libopenexr-dev

# `make demo`: durer's own demo scene, with shadows and 25 jittered samples
# per pixel (the checkered floor's horizon turns to fine noise, not moire);
# it builds only the library and the CLI.
DEMO_SCENE := scenes/demo.txt
DEMO_OUT   := $(BUILD)/demo.$(if $(CLI_WITH_PNG),png,ppm)
demo:
	@$(MAKE) --no-print-directory -s -j2 $(CLI_BIN)
	@$(CLI_BIN) render $(DEMO_SCENE) --size 640x400 --spp 25 --jitter --shadows --quiet -o $(DEMO_OUT)
	@echo "durer rendered $(DEMO_SCENE) to $(DEMO_OUT)"
