# mk/cross.mk -- the library and its unit tests on other machines and
# compilers (tests/cross/README.md): each target rebuilds the library in its
# own folder $(BUILD)/cross/TARGET with another CC and EXTRA_CFLAGS, runs
# the unit tests (foreign ones under qemu-user) and the ray corpus, and
# prints one line:  cross TARGET: N passed, N failed, answers identical: yes|no
#
#   make cross                     every target (CROSS_TARGETS)
#   make cross CROSS_TARGETS=s390x one of them
#   make check                     includes the s390x (big-endian) line
#
# The cross builds link statically (but tcc's) and use the cmocka shim
# tests/cross/cmocka_shim.h: Debian has no cmocka for musl, nor a static one.

CROSS_TARGETS ?= x86-64 x86-64-sse x86-64-portable armhf arm64 s390x i686 i686-x87 musl tcc
CROSS_PACKAGES := qemu-user gcc-arm-linux-gnueabihf gcc-aarch64-linux-gnu gcc-s390x-linux-gnu gcc-i686-linux-gnu \
                  musl-tools tcc

# What tools/check-cross builds in a target's folder: the unit tests, the
# image-bytes test (the command's own writers, no library) and the corpus.
CROSS_CLI_SRC := cli/image_ppm.c cli/image_format.c
.PHONY: cross cross-build
cross-build: $(UNIT_BIN) $(BUILD)/tests/cross/test_image_bytes $(BUILD)/tests/cross/corpus

$(BUILD)/tests/cross/test_image_bytes: tests/cross/test_image_bytes.c $(CROSS_CLI_SRC) cli/image.h
	@mkdir -p $(dir $@)
	$(CC) $(TEST_CPPFLAGS) -Icli $(TEST_CFLAGS) $< $(CROSS_CLI_SRC) -o $@ $(TEST_LIBS) $(EXTRA_LDFLAGS)

$(BUILD)/tests/cross/corpus: tests/cross/corpus.c $(LIB_A)
	@mkdir -p $(dir $@)
	$(CC) $(TEST_CPPFLAGS) $(TEST_CFLAGS) $< -o $@ $(LIB_A) -lm -lpthread $(EXTRA_LDFLAGS)

cross:
	@sh tools/ensure-packages $(CROSS_PACKAGES)
	@sh tools/check-cross "$(MAKE)" $(BUILD) $(CROSS_TARGETS)

# make check's s390x line leaves out the two randomised structure-against-
# brute-force tests (several minutes under qemu-s390x); the corpus still
# compares the BVH and the grid with brute force on every scene there.
CROSS_CHECK_SKIP := test_accel test_accel_edges
CHECK_SUITES += 'CROSS_SKIP="$(CROSS_CHECK_SKIP)" sh tools/check-cross "$(MAKE)" $(BUILD) s390x'
DEB_PACKAGES += qemu-user gcc-s390x-linux-gnu
