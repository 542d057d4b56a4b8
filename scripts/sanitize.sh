#!/usr/bin/env bash
# Builds clshade and a set of tests with AddressSanitizer and UndefinedBehaviorSanitizer
# (clang, -DCLSHADE_SANITIZE=address,undefined: float-cast-overflow included, no recovery)
# in build-sanitize/ and runs them: every loader, rasterizer, image and CLI test, and one
# kernel test per pass on PoCL (whose own code is not instrumented). scripts/test.sh runs it.
#   scripts/sanitize.sh
set -euo pipefail
cd "$(dirname "$0")/.."
out=build-sanitize

if ! command -v clang++ >/dev/null; then
  echo "sanitize: clang++ not found; scripts/setup.sh installs it" >&2
  exit 1
fi
# Host-only suites run whole; kernel suites run one test per pass.
host_tests=(scene_loader_test raster_test image_test cli_test bvh_test pixel_filter_test sampler_test texture_test
            texture_loading_test khronos_samples_test frame_error_test)
declare -A kernel_tests=(
  [direct_lighting_test]='*WholeFrameMatchesReference*'
  [gbuffer_view_test]='*MatchesReferenceForNormalsAndDepth*'
  [antialiased_direct_test]='*AntialiasedDirectReference.MatchesReference*'
  [path_trace_test]='*MatchesReferenceSampleForSample*blinn_phong_sobol_camera_rays_wide:*camera_rays_wide_textured:*camera_rays_wide_alpha_masked'
  [path_wavefront_test]='*small_waves*:WavefrontWaves.*'
  [texture_shading_test]='*MatchesTheReferenceForEveryModel*'
  [normal_texture_test]='Tangents.*:*NormalTextureShading.MatchesTheReferenceForEveryModel*'
  [alpha_mask_test]='*'
  [ray_trace_test]='*ClosestHitMatchesReferenceOnLightingScene*'
  [saturation_test]='*'
  [texel_storage_test]='*TheDirectPassGivesTheSameColours*:TexelStorageNames.*'
  [vertex_shading_test]='*UnspecialisedProgramGivesTheSameImage*'
)

CC=clang CXX=clang++ cmake -S . -B "$out" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCLSHADE_SANITIZE=address,undefined >/dev/null
cmake --build "$out" -j"$(nproc)" --target clshade "${host_tests[@]}" "${!kernel_tests[@]}"

export POCL_DEVICES="${POCL_DEVICES:-pthread basic}"
unset OMP_PROC_BIND
# PoCL and its LLVM are not instrumented and keep allocations for the process's life: no
# leak checking. Everything else stops at the first report.
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=0:halt_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
failed=()
for t in "${host_tests[@]}"; do
  echo "sanitize: $t"
  "$out/tests/$t" --gtest_brief=1 || failed+=("$t")
done
for t in "${!kernel_tests[@]}"; do
  echo "sanitize: $t (${kernel_tests[$t]})"
  # The listing is read whole before grep looks at it: `grep -q` stops at its first match, and
  # a test binary still writing then dies of SIGPIPE, which pipefail reports as a failure.
  listed=$("$out/tests/$t" --gtest_list_tests --gtest_filter="${kernel_tests[$t]}") || listed=""
  if ! grep -q '^  ' <<<"$listed"; then
    echo "sanitize: the filter selects no test of $t" >&2
    failed+=("$t")
    continue
  fi
  "$out/tests/$t" --gtest_brief=1 --gtest_filter="${kernel_tests[$t]}" || failed+=("$t")
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "sanitize: FAILED: ${failed[*]}" >&2
  exit 1
fi
echo "sanitize: every test passed under AddressSanitizer and UndefinedBehaviorSanitizer"
