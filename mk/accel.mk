# mk/accel.mk -- the acceleration benchmark (docs/performance.md).
#
#   make bench         every workload (1k..1M-triangle height fields, the
#                      course bunnies, glmark2's bunny, the uneven mesh),
#                      POV-Ray, the chart
#   make bench-quick   the same at small sizes, under a minute
#   make bench BENCH_ARGS="--obj FILE"   add any OBJ
#
# durer-bench links Embree 3 (Debian libembree-dev), which only `make bench`
# and `make bench-quick` install; the library and `make check` never need it.
# Results: $(BUILD)/bench/results.csv, scaling.dat and scaling.svg.

BENCH_PACKAGES := libembree-dev glmark2-data gnuplot-nox povray
BENCH_SRC := $(sort $(wildcard bench/*.c))
BENCH_BIN := $(BUILD)/bin/durer-bench
BENCH_DIR := $(BUILD)/bench
BENCH_ARGS ?=

# The course scenes reach POV-Ray through durer-verify's translator.
BENCH_VERIFY := verify/translate.c verify/structure.c verify/reader.c cli/methods.c

$(BENCH_BIN): $(BENCH_SRC) $(BENCH_VERIFY) bench/bench.h verify/verify.h cli/methods.h lib/include/durer.h $(LIB_A)
	@mkdir -p $(dir $@)
	$(CC) $(WARN) $(OPT) -g -Ilib/include -Iverify -Icli -D_POSIX_C_SOURCE=200809L $(BENCH_SRC) $(BENCH_VERIFY) -o $@ \
	    $(LIB_A) -lembree3 -lm -lpthread $(EXTRA_LDFLAGS)

.PHONY: bench bench-quick bench-deps bench-chart
bench-deps:
	@sh tools/ensure-packages $(BENCH_PACKAGES)

bench: bench-deps
	@$(MAKE) --no-print-directory $(BENCH_BIN)
	@mkdir -p $(BENCH_DIR)
	$(BENCH_BIN) --out $(BENCH_DIR) $(BENCH_ARGS)
	@$(MAKE) --no-print-directory bench-chart

bench-quick: bench-deps
	@$(MAKE) --no-print-directory $(BENCH_BIN)
	@mkdir -p $(BENCH_DIR)
	$(BENCH_BIN) --quick --no-povray --out $(BENCH_DIR) $(BENCH_ARGS)
	@$(MAKE) --no-print-directory bench-chart

bench-chart:
	@if [ -s $(BENCH_DIR)/scaling.dat ]; then \
	    gnuplot -e "data='$(BENCH_DIR)/scaling.dat'; out='$(BENCH_DIR)/scaling.svg'" bench/scaling.gp && \
	    echo "chart: $(BENCH_DIR)/scaling.svg"; fi

# The other traversal paths must give the very same hits as the AVX2 one
# this machine takes: the acceleration tests run again on libraries built
# with -DDR_ACCEL_NO_AVX2 (SSE only) and -DDR_ACCEL_PORTABLE (plain C).
ACCEL_VARIANT = '$(MAKE) --no-print-directory -s BUILD=$(BUILD)/$(1) EXTRA_CFLAGS="$(EXTRA_CFLAGS) $(2)" \
    $(BUILD)/$(1)/tests/unit/test_accel $(BUILD)/$(1)/tests/unit/test_accel_edges >/dev/null && \
    $(BUILD)/$(1)/tests/unit/test_accel && $(BUILD)/$(1)/tests/unit/test_accel_edges'
CHECK_SUITES += $(call ACCEL_VARIANT,accel-sse,-DDR_ACCEL_NO_AVX2) $(call ACCEL_VARIANT,accel-portable,-DDR_ACCEL_PORTABLE)
