# mk/verify.mk -- durer against POV-Ray (verify/, docs/verification.md).
#
#   $(BUILD)/bin/durer-verify   the translator, runner, diff and report writer
#   make verify                 every scene in scenes/ and every course scene,
#                               report in $(VERIFY_REPORT)/index.html, and the
#                               shadow scenes again with shadows (.../shadows/)
#   make check                  the harness tests (tests/verify/) and a fast
#                               subset of scenes at 64x64
# verify/ uses only lib/include/durer.h, libc and libm; POV-Ray is run as a
# program (Debian package povray).

VERIFY_SRC     := $(sort $(wildcard verify/*.c))
VERIFY_LIB_SRC := $(filter-out verify/main.c,$(VERIFY_SRC))
VERIFY_OBJ     := $(VERIFY_LIB_SRC:%.c=$(BUILD)/obj/%.o)
VERIFY_BIN     := $(BUILD)/bin/durer-verify
VERIFY_CFLAGS   = $(WARN) $(OPT) -g -Ilib/include -Iverify -D_POSIX_C_SOURCE=200809L $(EXTRA_CFLAGS)
VERIFY_THRESHOLDS := verify/thresholds.conf

$(BUILD)/obj/verify/%.o: verify/%.c verify/verify.h lib/include/durer.h
	@mkdir -p $(dir $@)
	$(CC) $(VERIFY_CFLAGS) -DVF_THRESHOLDS_FILE='"$(CURDIR)/$(VERIFY_THRESHOLDS)"' -c $< -o $@

$(VERIFY_BIN): $(VERIFY_OBJ) $(BUILD)/obj/verify/main.o $(LIB_A)
	@mkdir -p $(dir $@)
	$(CC) $(OPT) -o $@ $(BUILD)/obj/verify/main.o $(VERIFY_OBJ) $(LIB_A) $(LIBS_CORE) $(EXTRA_LDFLAGS)

# Harness tests: tests/verify/test_*.c, cmocka, linked with verify's objects.
VERIFY_TEST_SRC := $(sort $(wildcard tests/verify/test_*.c))
VERIFY_TEST_BIN := $(VERIFY_TEST_SRC:tests/verify/%.c=$(BUILD)/tests/verify/%)

$(VERIFY_TEST_BIN): $(BUILD)/tests/verify/%: tests/verify/%.c tests/unit/testutil.h verify/verify.h \
                    $(VERIFY_OBJ) $(LIB_A)
	@mkdir -p $(dir $@)
	$(CC) $(TEST_CPPFLAGS) -Iverify $(TEST_CFLAGS) $< -o $@ $(VERIFY_OBJ) $(LIB_A) $(TEST_LIBS) $(EXTRA_LDFLAGS)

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

.PHONY: verify verify-bin
verify-bin: $(VERIFY_BIN)
all: $(VERIFY_BIN)

verify: $(VERIFY_BIN)
	@sh tools/ensure-packages povray
	$(VERIFY_BIN) --size $(VERIFY_SIZE) --report $(VERIFY_REPORT) $(VERIFY_SCENES)
	$(VERIFY_BIN) --size $(VERIFY_SIZE) --report $(VERIFY_REPORT)/shadows --shadows $(VERIFY_SHADOW_SCENES)

CHECK_PREREQS += $(VERIFY_BIN) $(VERIFY_TEST_BIN)
CHECK_SUITES  += $(VERIFY_TEST_BIN) "$(VERIFY_BIN) --size 64x64 $(VERIFY_CHECK_SCENES)"
DEB_PACKAGES  += povray
