# mk/features.mk -- the features a build may leave out (the table:
# lib/features.mk): the unit tests see the library's DURER_FEATURE_ flags,
# and make check builds the minimal core (cast mesh bvh) and runs its test
# (tools/check-features).
TEST_CPPFLAGS += $(FEATURE_FLAGS)
CHECK_SUITES += 'sh tools/check-features "$(MAKE)" $(BUILD)'

# make sizes: the .text of the full and the minimal library per target.
.PHONY: sizes
sizes:
	@sh tools/feature-sizes "$(MAKE)" $(BUILD)
