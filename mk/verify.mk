# mk/verify.mk -- durer against POV-Ray (verify/, docs/verification.md).
#
#   $(BUILD)/bin/durer-verify   the translator, runner, diff and report writer
#   make verify                 every scene in scenes/ and every course scene,
#                               under every accelerator and method value that
#                               applies (--all-methods), one row each,
#                               report in $(VERIFY_REPORT)/index.html, and the
#                               shadow scenes again with shadows (.../shadows/),
#                               each report linking the other
#   make check                  the harness tests (tests/verify/), a fast
#                               subset of scenes at 64x64, and every method on
#                               a smaller one
#   make install                also $(PREFIX)/bin/durer-verify and its limits,
#                               $(PREFIX)/share/durer/thresholds.conf
# verify/ uses only lib/include/durer.h, libc, libm and libpng; POV-Ray is run
# as a program (Debian package povray).  durer-verify is built only when
# pkg-config finds libpng, so `make` and `make demo` need only a C compiler;
# `make verify` installs libpng-dev (as root) when it is missing.

VERIFY_WITH_PNG := $(shell pkg-config --exists libpng 2>/dev/null && echo 1)
# libpng's headers are included with -isystem: -pedantic is for our code.
VERIFY_PNG_CFLAGS := $(if $(VERIFY_WITH_PNG),$(patsubst -I%,-isystem %,$(shell pkg-config --cflags libpng)))
VERIFY_PNG_LIBS   := $(if $(VERIFY_WITH_PNG),$(shell pkg-config --libs libpng))

VERIFY_SRC     := $(sort $(wildcard verify/*.c))
VERIFY_LIB_SRC := $(filter-out verify/main.c,$(VERIFY_SRC))
# --method KEY=VALUE is parsed by the durer command's own cli/methods.c.
VERIFY_OBJ     := $(VERIFY_LIB_SRC:%.c=$(BUILD)/obj/%.o) $(BUILD)/obj/cli/methods.o
VERIFY_BIN     := $(BUILD)/bin/durer-verify
VERIFY_CFLAGS   = $(WARN) $(OPT) -g -Ilib/include -Iverify -Icli -D_POSIX_C_SOURCE=200809L $(VERIFY_PNG_CFLAGS) $(EXTRA_CFLAGS)
VERIFY_THRESHOLDS := verify/thresholds.conf
VERIFY_LIBS     = $(VERIFY_PNG_LIBS) $(LIBS_CORE)

# The installed copy reads the installed thresholds: its main.o is built
# with that path, and rebuilt when PREFIX changes (the stamp holds it).
VERIFY_SHARE       = $(PREFIX)/share/durer
VERIFY_INST_DIR   := $(BUILD)/obj/verify-install
VERIFY_INST_BIN   := $(VERIFY_INST_DIR)/durer-verify
VERIFY_INST_STAMP := $(VERIFY_INST_DIR)/prefix

# The shadow run's report sits in the main one's folder.
VERIFY_SHADOW_DIR := shadows

# The course scenes, kept in the repository (scenes/mit6837/README.md).
VERIFY_COURSE := scenes/mit6837
VERIFY_SCENES := $(sort $(wildcard scenes/*.txt)) $(sort $(wildcard $(VERIFY_COURSE)/scene*.txt))
# Shadow rays are off by default (durer's default, and the translation's
# no_shadow); the course's shadow assignments and durer's lights are run
# again with --shadows into a second report.
VERIFY_SHADOW_SCENES := $(sort $(wildcard scenes/lights_*.txt)) \
    $(sort $(wildcard $(VERIFY_COURSE)/scene4_*.txt $(VERIFY_COURSE)/scene6_*.txt))
VERIFY_SIZE   ?= 96x96
VERIFY_REPORT ?= $(BUILD)/verify-report

# The fast subset for `make check`: one scene per feature, small images.
VERIFY_CHECK_SCENES := $(sort $(wildcard scenes/*.txt)) \
    $(wildcard $(addprefix $(VERIFY_COURSE)/,scene1_07.txt scene2_06_plane.txt scene2_08_cube.txt \
        scene2_15_crazy_transforms.txt scene3_04_bunny_mesh_1k.txt scene3_09_exponent_variations.txt \
        scene4_02_colored_shadows.txt scene6_13_checkerboard.txt))

# ... every method and accelerator on a few scenes that hold every kind of
# object the methods act on (spheres, boxes, triangles and meshes,
# instances) and pixels on shared edges ...
VERIFY_CHECK_METHOD_SCENES := $(addprefix scenes/,sphere.txt box.txt mesh_instanced.txt edges_on_pixels.txt)

# ... and the shadow pass over durer's lights and the course's shadow
# assignment (shadow rays start on surfaces: where self-hits would show).
VERIFY_CHECK_SHADOW_SCENES := $(sort $(wildcard scenes/lights_*.txt $(VERIFY_COURSE)/scene4_0*.txt))

# Harness tests: tests/verify/test_*.c, cmocka, linked with verify's objects;
# they also run the built durer-verify (exit codes, the report).
VERIFY_TEST_SRC := $(sort $(wildcard tests/verify/test_*.c))
VERIFY_TEST_BIN := $(VERIFY_TEST_SRC:tests/verify/%.c=$(BUILD)/tests/verify/%)

.PHONY: verify verify-bin install-verify
verify-bin: $(VERIFY_BIN)
DEB_PACKAGES += povray libpng-dev

ifeq ($(VERIFY_WITH_PNG),1)

$(BUILD)/obj/verify/%.o: verify/%.c verify/verify.h cli/methods.h lib/include/durer.h
	@mkdir -p $(dir $@)
	$(CC) $(VERIFY_CFLAGS) -DVF_THRESHOLDS_FILE='"$(CURDIR)/$(VERIFY_THRESHOLDS)"' -c $< -o $@

$(VERIFY_BIN): $(VERIFY_OBJ) $(BUILD)/obj/verify/main.o $(LIB_A)
	@mkdir -p $(dir $@)
	$(CC) $(OPT) -o $@ $(BUILD)/obj/verify/main.o $(VERIFY_OBJ) $(LIB_A) $(VERIFY_LIBS) $(EXTRA_LDFLAGS)

$(VERIFY_TEST_BIN): $(BUILD)/tests/verify/%: tests/verify/%.c tests/unit/testutil.h verify/verify.h \
                    $(VERIFY_OBJ) $(LIB_A) $(VERIFY_BIN)
	@mkdir -p $(dir $@)
	$(CC) $(TEST_CPPFLAGS) -Iverify -Icli $(VERIFY_PNG_CFLAGS) $(TEST_CFLAGS) $< -o $@ $(VERIFY_OBJ) $(LIB_A) \
	    $(VERIFY_PNG_LIBS) $(TEST_LIBS) $(EXTRA_LDFLAGS)

$(shell mkdir -p $(VERIFY_INST_DIR) && [ "$$(cat $(VERIFY_INST_STAMP) 2>/dev/null)" = "$(PREFIX)" ] || \
        echo "$(PREFIX)" > $(VERIFY_INST_STAMP))

$(VERIFY_INST_DIR)/main.o: verify/main.c verify/verify.h cli/methods.h lib/include/durer.h $(VERIFY_INST_STAMP)
	$(CC) $(VERIFY_CFLAGS) -DVF_THRESHOLDS_FILE='"$(VERIFY_SHARE)/thresholds.conf"' -c $< -o $@

$(VERIFY_INST_BIN): $(VERIFY_OBJ) $(VERIFY_INST_DIR)/main.o $(LIB_A)
	$(CC) $(OPT) -o $@ $(VERIFY_INST_DIR)/main.o $(VERIFY_OBJ) $(LIB_A) $(VERIFY_LIBS) $(EXTRA_LDFLAGS)

all: $(VERIFY_BIN)

# Both runs, even when the first FAILs; the first non-zero status is make's.
verify: $(VERIFY_BIN)
	@sh tools/ensure-packages povray
	@$(VERIFY_BIN) --size $(VERIFY_SIZE) --all-methods --report $(VERIFY_REPORT) \
	    --link-report $(VERIFY_SHADOW_DIR)/index.html $(VERIFY_SCENES); a=$$?; \
	$(VERIFY_BIN) --size $(VERIFY_SIZE) --report $(VERIFY_REPORT)/$(VERIFY_SHADOW_DIR) \
	    --link-report ../index.html --shadows $(VERIFY_SHADOW_SCENES); b=$$?; \
	[ $$a != 0 ] && exit $$a; exit $$b

# `make install` puts durer-verify beside the command, and its limits in
# $(PREFIX)/share/durer/ where the installed copy looks for them.
install: install-verify
install-verify: $(VERIFY_INST_BIN)
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(VERIFY_SHARE)
	install -m 755 $(VERIFY_INST_BIN) $(DESTDIR)$(PREFIX)/bin/durer-verify
	install -m 644 $(VERIFY_THRESHOLDS) $(DESTDIR)$(VERIFY_SHARE)/thresholds.conf

CHECK_PREREQS += $(VERIFY_BIN) $(VERIFY_TEST_BIN)
CHECK_SUITES  += $(VERIFY_TEST_BIN) "$(VERIFY_BIN) --size 64x64 $(VERIFY_CHECK_SCENES)" \
                 "$(VERIFY_BIN) --size 64x64 --all-methods $(VERIFY_CHECK_METHOD_SCENES)" \
                 "$(VERIFY_BIN) --size 64x64 --shadows $(VERIFY_CHECK_SHADOW_SCENES)"

else

VERIFY_NO_PNG := durer-verify needs libpng (Debian package libpng-dev), which pkg-config does not find

$(VERIFY_BIN) $(VERIFY_TEST_BIN):
	@echo "$(VERIFY_NO_PNG)" >&2; exit 1

# Install what is missing (as root), then start again so pkg-config is asked
# anew; VERIFY_PNG_RETRY stops a second round.
verify:
	@if [ -n "$(VERIFY_PNG_RETRY)" ]; then echo "$(VERIFY_NO_PNG), even after installing it" >&2; exit 1; fi
	@echo "$(VERIFY_NO_PNG); installing it" >&2
	@sh tools/ensure-packages libpng-dev povray && $(MAKE) --no-print-directory verify VERIFY_PNG_RETRY=1

install: install-verify
install-verify:
	@echo "durer-verify not installed: $(VERIFY_NO_PNG)" >&2

# make check installs libpng-dev first (DEB_PACKAGES); without it the
# harness cannot be built, which is one failure, said.
CHECK_SUITES += "echo '$(VERIFY_NO_PNG)'; exit 1"

endif
