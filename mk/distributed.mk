# mk/distributed.mk -- renders split across machines (docs/distributed.md):
# tools/parallel-render over GNU parallel, checked in make check against a
# single render byte for byte; and `make slurm-test`, not in make check,
# which starts a one-node Slurm cluster on this machine for
# tools/slurm/render.sbatch and stops it again.

CHECK_PREREQS += $(CLI_BIN)
CHECK_SUITES  += "sh tools/check-parallel-render '$(BUILD)'"
DEB_PACKAGES  += parallel

.PHONY: slurm-test
slurm-test: $(CLI_BIN)
	@sh tools/ensure-packages slurm-wlm munge
	@sh tools/slurm/test-cluster '$(BUILD)'

.PHONY: ssh-test
ssh-test: $(CLI_BIN)
	@sh tools/ensure-packages openssh-server rsync
	@sh tools/check-ssh-render '$(BUILD)'
