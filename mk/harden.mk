# mk/harden.mk -- robustness suites (docs/robustness.md): libFuzzer targets
# (fuzz/), the unit and CLI suites under ASan+UBSan, concurrent casts and a
# threaded render under TSan, the CLI suite under valgrind, and the corpus
# of bad inputs (tests/bad/).  Each sanitizer gets its own build folder
# under $(BUILD), made by running this Makefile again with EXTRA_CFLAGS.
#
#   make fuzz [FUZZ_TIME=60]   fuzz each target FUZZ_TIME seconds
#   make check                 includes every suite below, fuzzing briefly

HARDEN_CC   ?= clang
SAN_ASAN    := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
SAN_TSAN    := -fsanitize=thread
FUZZ_TIME   ?= 60
# make check fuzzes a fixed number of inputs per target, about 30 s each on
# this project's machines, reproducibly (fuzz/run); FUZZ_CHECK_TIME caps it.
FUZZ_CHECK_RUNS ?= scene:400000 obj:140000 geometry:25000
FUZZ_CHECK_TIME ?= 120
FUZZ_TARGETS := scene obj geometry
# relative, so the fuzz targets see the same names on every machine
COURSE_DIR  := scenes/mit6837
ASSIMP_OBJ  := /usr/share/assimp/models

DEB_PACKAGES += clang libclang-rt-14-dev valgrind assimp-testmodels

# A sub-make of this Makefile in a sanitizer's own build folder.
harden_make = $(MAKE) --no-print-directory -s BUILD=$(BUILD)/$(1) CC=$(HARDEN_CC) OPT=-O1 \
              EXTRA_CFLAGS="$(2)" EXTRA_LDFLAGS="$(2)"

# ---------------------------------------------------------------- fuzzing
# The library is built with coverage for libFuzzer plus ASan and UBSan; the
# targets link it.  fuzz/run seeds each target, fuzzes it, and replays the
# regression corpus tests/regress/<target>/ (inputs that once failed).
FUZZ_DIR := $(BUILD)/fuzz
# No stack-depth feature: functions that realign their stack (the AVX2 BVH
# walk) make the depth depend on where ASLR put the stack, so the same
# input gave libFuzzer different features from run to run.
FUZZ_COV := -fsanitize=fuzzer-no-link -fno-sanitize-coverage=stack-depth
FUZZ_BIN := $(FUZZ_TARGETS:%=$(FUZZ_DIR)/bin/fuzz_%)

.PHONY: fuzz fuzz-build fuzz-lib
fuzz-lib:
	@$(call harden_make,fuzz,$(FUZZ_COV) $(SAN_ASAN)) $(FUZZ_DIR)/lib/libdurer.a

$(FUZZ_DIR)/bin/fuzz_%: fuzz/fuzz_%.c $(wildcard fuzz/*.h) fuzz-lib
	@mkdir -p $(dir $@)
	$(HARDEN_CC) $(WARN) -O1 -g -Ilib/include -D_POSIX_C_SOURCE=200809L -fsanitize=fuzzer -fno-sanitize-coverage=stack-depth $(SAN_ASAN) \
	    $< -o $@ $(FUZZ_DIR)/lib/libdurer.a -lm -lpthread

fuzz-build: $(FUZZ_BIN)

fuzz: fuzz-build
	@sh fuzz/run "$(COURSE_DIR)" $(ASSIMP_OBJ) $(FUZZ_DIR) $(FUZZ_TIME)

# -------------------------------------------------------------- sanitizers
# Run inside the sanitizer builds: the CLI suite against that build's own
# `durer`, then the bad-input corpus against it (leaks and UB abort there).
.PHONY: harden-cli harden-concurrent harden-valgrind-cli
harden-cli: $(CLI_BIN) $(CLI_TEST_BIN)
	@sh tools/run-tests $(CLI_TEST_BIN) "sh tests/bad/run $(CLI_BIN) $(BUILD)/bad"

# The threaded render and 8 threads casting into one committed scene.
$(BUILD)/tests/harden/concurrent: tests/harden/concurrent.c $(LIB_A)
	@mkdir -p $(dir $@)
	$(CC) $(TEST_CPPFLAGS) $(TEST_CFLAGS) $< -o $@ $(LIB_A) -lm -lpthread $(EXTRA_LDFLAGS)
harden-concurrent: $(BUILD)/tests/harden/concurrent
	@TSAN_OPTIONS="halt_on_error=1 exitcode=66" $< tests/harden/scene.txt

# The CLI suite and the bad inputs with every `durer` they start run by
# valgrind: in this build folder bin/durer is a script that runs the real
# one (HARDEN_DURER) under memcheck; tests/harden/valgrind-summary counts
# the runs with errors or leaks.
harden-valgrind-cli: $(CLI_TEST_BIN)
	@sh tests/harden/valgrind-wrap $(HARDEN_DURER) $(BUILD)/bin/durer $(BUILD)/valgrind-logs
	@sh tools/run-tests $(CLI_TEST_BIN) "sh tests/bad/run $(BUILD)/bin/durer $(BUILD)/bad"; \
	    sh tests/harden/valgrind-summary $(BUILD)/valgrind-logs

CHECK_PREREQS += fuzz-build
CHECK_SUITES  += 'FUZZ_SEED=1 FUZZ_RUNS="$(FUZZ_CHECK_RUNS)" sh fuzz/run "$(COURSE_DIR)" $(ASSIMP_OBJ) $(FUZZ_DIR) $(FUZZ_CHECK_TIME)' \
                 'sh tests/bad/run $(CLI_BIN) $(BUILD)/bad' \
                 '$(call harden_make,asan,$(SAN_ASAN)) test' \
                 '$(call harden_make,asan,$(SAN_ASAN)) harden-cli' \
                 '$(call harden_make,tsan,$(SAN_TSAN)) harden-concurrent' \
                 '$(MAKE) --no-print-directory -s BUILD=$(BUILD)/valgrind HARDEN_DURER=$(abspath $(CLI_BIN)) harden-valgrind-cli'
