#!/usr/bin/env bash
# Cross-machine spread of the regression studies, emulated on one machine (baselines/tolerances.yaml).
#
#   tools/regression_spread.sh [OUT]        (default OUT: results/spread; about 2 minutes a setting)
#
# Runs every study of studies/regression/ once per setting into OUT/<setting>/ and prints, per
# tolerance family, how far each setting falls from the first, all of them together, and all of them
# from the stored baselines (python -m gaitstudy.regression.spread).
# The settings are what differs between machines of one image: the BLAS kernels that NumPy's and
# SciPy's OpenBLAS pick for the processor (OPENBLAS_CORETYPE; CasADi's own OpenBLAS, which IPOPT and
# MUMPS use, is a fixed CORE2 build and ignores it), BLAS threads, glibc's libm variants and NumPy's
# SIMD loops on a processor without AVX2/FMA (GLIBC_TUNABLES, NPY_DISABLE_CPU_FEATURES), and the job
# order (serial, with one built NLP kept per worker, against two workers).  SkylakeX kernels need
# AVX-512: on a processor without it they stop with an illegal instruction, so they are left out.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results/spread}
bin=${VENV:-.venv}/bin
settings=(
  "default|"
  "prescott|OPENBLAS_CORETYPE=Prescott"
  "nehalem|OPENBLAS_CORETYPE=Nehalem"
  "sandybridge|OPENBLAS_CORETYPE=Sandybridge"
  "threads1|OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1"
  "no_avx2_fma|OPENBLAS_CORETYPE=Sandybridge GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA NPY_DISABLE_CPU_FEATURES=AVX2,FMA3"
  "serial_one_built|GAITSTUDY_BUILT_LIMIT=1 JOBS=1"
)
roots=()
for entry in "${settings[@]}"; do
  name=${entry%%|*}
  vars=${entry#*|}
  root=$out/$name
  rm -rf "$root" && mkdir -p "$root"
  start=$(date +%s)
  for study in studies/regression/*.yaml; do
    # shellcheck disable=SC2086  # vars is a list of NAME=VALUE words
    env JOBS=2 $vars bash -c "\"$bin/gaitstudy\" run \"$study\" --out \"$root\" --jobs \"\$JOBS\"" \
      > "$root/$(basename "$study" .yaml).log" 2>&1 || true
  done
  echo "$name ($vars): $(( $(date +%s) - start )) s"
  roots+=("$root")
done
spread() { "$bin/python" -m gaitstudy.regression.spread --tolerances baselines/tolerances.yaml "$@"; }
for root in "${roots[@]:1}"; do
  echo; echo "== $(basename "$root") against $(basename "${roots[0]}")"; spread "${roots[0]}" "$root"
done
echo; echo "== every setting against $(basename "${roots[0]}")"; spread "${roots[@]}"
echo; echo "== every setting against baselines/ (recorded on another machine)"; spread baselines "${roots[@]}"
