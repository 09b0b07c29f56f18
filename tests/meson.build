cmocka_dep = dependency('cmocka')

unit_tests = ['geometry', 'camera', 'sample', 'materials', 'parse_scene', 'transforms', 'ply', 'render', 'sampled', 'accel', 'milestones', 'wavefront', 'concurrent', 'extending', 'textures', 'lights', 'brdfs']
threads_dep = dependency('threads')
foreach t : unit_tests
  exe = executable('test_' + t, 'c/test_' + t + '.c', dependencies : [core_dep, cmocka_dep, threads_dep],
    c_args : ['-DRTLAB_SOURCE_ROOT="@0@"'.format(meson.project_source_root())])
  test(t, exe, suite : 'unit', timeout : 120)
endforeach

course_scenes = get_option('course_scenes')
if course_scenes == ''
  course_scenes = meson.project_source_root() / '..' / 'shared' / 'scenes' / 'course' / 'hw1'
endif
course_scenes_hw2 = get_option('course_scenes_hw2')
if course_scenes_hw2 == ''
  course_scenes_hw2 = meson.project_source_root() / '..' / 'shared' / 'scenes' / 'course' / 'hw2'
endif
course_scenes_hw3 = get_option('course_scenes_hw3')
if course_scenes_hw3 == ''
  course_scenes_hw3 = meson.project_source_root() / '..' / 'shared' / 'scenes' / 'course' / 'hw3'
endif
course_scenes_hw4 = get_option('course_scenes_hw4')
if course_scenes_hw4 == ''
  course_scenes_hw4 = meson.project_source_root() / '..' / 'shared' / 'scenes' / 'course' / 'hw4'
endif
course_scenes_hw5 = get_option('course_scenes_hw5')
if course_scenes_hw5 == ''
  course_scenes_hw5 = meson.project_source_root() / '..' / 'shared' / 'scenes' / 'course' / 'hw5'
endif

conformance = executable('conformance', 'c/conformance.c', dependencies : [core_dep, omp_dep],
  c_args : ['-DRTLAB_SOURCE_ROOT="@0@"'.format(meson.project_source_root())])
test('conformance', conformance, suite : 'conformance', timeout : 3600, is_parallel : false,
  env : {'RTLAB_COURSE_SCENES_DEFAULT' : course_scenes,
         'RTLAB_COURSE_SCENES_HW2_DEFAULT' : course_scenes_hw2,
         'RTLAB_COURSE_SCENES_HW3_DEFAULT' : course_scenes_hw3,
         'RTLAB_COURSE_SCENES_HW4_DEFAULT' : course_scenes_hw4,
         'RTLAB_COURSE_SCENES_HW5_DEFAULT' : course_scenes_hw5,
         'RTLAB_CONFORMANCE_OUT' : meson.current_build_dir()})


bash = find_program('bash')
test('cli', bash, args : [files('cli/cli_test.sh'), rtlab_exe, meson.project_source_root()],
  suite : 'cli', timeout : 300, is_parallel : false)
subdir('fuzz')
