#!/bin/sh
# Container entrypoint: sizes the OpenMP / OpenBLAS thread pools to the CPU limit (cgroup v2
# cpu.max, else cgroup v1 cpu.cfs_quota_us / cpu.cfs_period_us, else the visible cores) and
# starts transmomo-server with the given flags.
set -eu
cpus=$(nproc)
if [ -r /sys/fs/cgroup/cpu.max ]; then
  read -r quota period < /sys/fs/cgroup/cpu.max || true
  if [ "${quota:-max}" != "max" ] && [ "${period:-0}" -gt 0 ]; then
    limit=$(( (quota + period - 1) / period ))
    [ "$limit" -ge 1 ] && [ "$limit" -lt "$cpus" ] && cpus=$limit
  fi
elif [ -r /sys/fs/cgroup/cpu/cpu.cfs_quota_us ] && [ -r /sys/fs/cgroup/cpu/cpu.cfs_period_us ]; then
  quota=$(cat /sys/fs/cgroup/cpu/cpu.cfs_quota_us)
  period=$(cat /sys/fs/cgroup/cpu/cpu.cfs_period_us)
  if [ "$quota" -gt 0 ] && [ "$period" -gt 0 ]; then
    limit=$(( (quota + period - 1) / period ))
    [ "$limit" -ge 1 ] && [ "$limit" -lt "$cpus" ] && cpus=$limit
  fi
fi
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"
# One LibTorch thread per inference slot, one slot per CPU.
exec transmomo-server --slots "${TRANSMOMO_SLOTS:-$cpus}" --threads_per_slot 1 "$@"
