# Fuzz targets, built only with -Dfuzz=true and clang (libFuzzer): see
# `make fuzz`, which seeds them with the course scenes and tests/bad/.
if get_option('fuzz')
  if cc.get_id() != 'clang'
    error('-Dfuzz=true needs clang (CC=clang meson setup ...)')
  endif
  foreach t : ['scene', 'ply']
    executable('fuzz_' + t, 'fuzz_' + t + '.c', dependencies : [core_dep],
      c_args : ['-fsanitize=fuzzer'], link_args : ['-fsanitize=fuzzer'])
  endforeach
endif
