# mk/mutants.mk -- `make mutants`: every planted bug of tests/mutants/ in a
# scratch copy of the tree, judged by make check's own judges, one line per
# mutant and each judge's score (tools/run-mutants, docs/verification.md).
#
#   make mutants                         every patch, every judge
#   make mutants MUTANTS="tests/mutants/sphere-*.patch"   some of them
#   make mutants MUTANTS_ARGS=--first    stop at the first judge that catches
#   make mutants-scores                  the scores of the last run, even one cut short
#
# Not part of make check: each mutant rebuilds and runs the suites below.
# The scratch tree is $(MUTANTS_DIR)/tree with its own build folder there.

MUTANTS      ?= $(sort $(wildcard tests/mutants/*.patch))
MUTANTS_DIR  ?= $(BUILD)/mutants
MUTANTS_JOBS ?= 2
MUTANTS_ARGS ?=

# Inside the scratch tree: the regression corpus replayed without
# libFuzzer (tests/mutants/replay.c), one binary per fuzz target.
MUTANTS_REPLAY_BIN := $(FUZZ_TARGETS:%=$(BUILD)/tests/mutants/replay_%)
$(BUILD)/tests/mutants/replay_%: fuzz/fuzz_%.c tests/mutants/replay.c $(wildcard fuzz/*.h) $(LIB_A)
	@mkdir -p $(dir $@)
	$(CC) $(WARN) $(OPT) -g -Ilib/include -D_POSIX_C_SOURCE=200809L $< tests/mutants/replay.c -o $@ \
	    $(LIB_A) -lm -lpthread $(EXTRA_LDFLAGS)

# The judges, as make check runs them (each one line: NAME COMMAND), and
# what they need built.  The verify judge's POV-Ray runs go through a cache
# (tools/povray-cache): the same scene.pov gives the same frames.
MUTANTS_POVRAY = --povray $(CURDIR)/tools/povray-cache
.PHONY: mutants mutants-scores mutants-judges mutants-print-judges
# (a recipe, not prerequisites: verify.mk and robust.mk are read after this file)
mutants-judges:
	@$(MAKE) --no-print-directory $(LIB_A) $(UNIT_BIN) $(CLI_BIN) $(CLI_TEST_BIN) $(VERIFY_BIN) $(ROBUST_BIN) \
	    $(MUTANTS_REPLAY_BIN)
mutants-print-judges:
	@for b in $(UNIT_BIN); do echo "unit $${b##*/} $$b"; done
	@for b in $(CLI_TEST_BIN); do echo "cli $${b##*/} $$b"; done
	@echo "bad tests/bad sh tests/bad/run $(CLI_BIN) $(BUILD)/bad"
	@for t in $(FUZZ_TARGETS); do echo "bad regress/$$t env FUZZ_ALL_METHODS=1 DURER_FUZZ_OBJ_DIR=$(COURSE_DIR)" \
	    "$(BUILD)/tests/mutants/replay_$$t" tests/regress/$$t/*; done
	@echo "lab quick $(ROBUST_BIN) --quick"
	@echo "verify scenes $(VERIFY_BIN) $(MUTANTS_POVRAY) --size 64x64 $(VERIFY_CHECK_SCENES)"
	@echo "verify shadows $(VERIFY_BIN) $(MUTANTS_POVRAY) --size 64x64 --shadows $(VERIFY_CHECK_SHADOW_SCENES)"
	@echo "pixels scenes $(VERIFY_CHECK_SCENES)"
	@echo "pixels shadows $(VERIFY_CHECK_SHADOW_SCENES)"

mutants:
	@sh tools/run-mutants "$(MAKE)" $(MUTANTS_DIR) --jobs $(MUTANTS_JOBS) $(MUTANTS_ARGS) $(MUTANTS)

mutants-scores:
	@sh tools/run-mutants "$(MAKE)" $(MUTANTS_DIR) --scores
