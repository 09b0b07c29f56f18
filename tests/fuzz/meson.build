# Fuzz targets, built only with -Dfuzz=true and clang (libFuzzer).
# `ninja -C build-fuzz fuzz` (or `make fuzz`) runs each for fuzz_seconds,
# seeded with tests/bad/, experiments/scenes and the course scenes.
if get_option('fuzz')
  if cc.get_id() != 'clang'
    error('-Dfuzz=true needs clang (CC=clang meson setup ...)')
  endif
  fuzzers = []
  foreach t : ['scene', 'ply']
    fuzzers += executable('fuzz_' + t, 'fuzz_' + t + '.c', dependencies : [core_dep],
      c_args : ['-fsanitize=fuzzer'], link_args : ['-fsanitize=fuzzer'])
  endforeach
  run_target('fuzz', depends : fuzzers,
    command : [find_program('run.sh'), meson.project_build_root(), get_option('fuzz_seconds').to_string(),
               meson.project_source_root(), course_scenes, course_scenes_hw2, course_scenes_hw3])
endif
