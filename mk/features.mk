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

# make features-each: each feature left out alone (with what needs it)
# builds and passes test_features; a few minutes, so not part of make check.
feature_dependents = $(foreach g,$(FEATURES),$(if $(filter $(1),$(FEATURE_NEEDS_$(g))),$(g) $(call feature_dependents,$(g))))
.PHONY: features-each
features-each:
	@set -e; $(foreach f,$(FEATURES),echo "without $(strip $(f) $(call feature_dependents,$(f))):"; \
	    $(MAKE) --no-print-directory -s BUILD=$(BUILD)/without-$(f) \
	        DURER_FEATURES="$(filter-out $(f) $(call feature_dependents,$(f)),$(FEATURE_CORE) $(FEATURES))" \
	        lib $(BUILD)/without-$(f)/tests/unit/test_features; \
	    $(BUILD)/without-$(f)/tests/unit/test_features;)
