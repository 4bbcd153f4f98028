#!/usr/bin/env bash
# Checks a linked binary for AVX code that generic code could reach: every function that uses a
# ymm register must be a local symbol (the AVX2 copy of the QP solver core, which
# solver/mpc/CMakeLists.txt links with all but its entry points made local). A global or weak
# one means a template instance of that copy stood in for its generic twin, and the binary
# would stop with SIGILL on a CPU without AVX2. Also checks that the copy is there at all.
# Usage: check_avx2_isolation.sh BINARY
set -euo pipefail
binary=$1
declare -A type_at
while read -r address type _; do
  type_at[$address]=$type
done < <(nm --defined-only "$binary")
avx_functions=0
leaks=()
while read -r address name; do
  avx_functions=$((avx_functions + 1))
  type=${type_at[$address]:-?}
  if [ "$type" != t ]; then leaks+=("$type $name"); fi
done < <(objdump -d --no-show-raw-insn "$binary" | awk '
  /^[0-9a-f]+ <.*>:$/ { address = $1; name = $2; used = 0; next }
  /%ymm/ && !used { print address, name; used = 1 }')
if [ "$avx_functions" -eq 0 ]; then
  echo "no function uses AVX registers: the AVX2 copy of the QP solver is missing" >&2
  exit 1
fi
if [ ${#leaks[@]} -gt 0 ]; then
  echo "${#leaks[@]} of $avx_functions AVX functions are visible to generic code:" >&2
  printf '  %s\n' "${leaks[@]}" | c++filt | head -20 >&2
  exit 1
fi
factory=_ZN7pitwall19makeMpcQpEngineAvx2EiRKNS_13OcpQpSettingsE
if [ "$(nm --defined-only "$binary" | grep -c " T $factory\$")" != 1 ]; then
  echo "the AVX2 engine's factory is not in $binary" >&2
  exit 1
fi
echo "$avx_functions AVX functions, all local to the AVX2 copy of the QP solver"
