project('rtlab', 'c',
  version : '0.2.0',
  license : 'MIT',
  meson_version : '>= 1.0',
  default_options : ['c_std=c11', 'warning_level=2', 'buildtype=release', 'b_ndebug=if-release'])

cc = meson.get_compiler('c')
add_project_arguments('-D_GNU_SOURCE', language : 'c')
# No fused multiply-add contraction (clang's default, GCC's outside ISO C):
# the watertight triangle test needs the two triangles on either side of an
# edge to round that edge's function identically, and results should not
# change between compilers or with -march=native.
add_project_arguments('-ffp-contract=off', language : 'c')

m_dep = cc.find_library('m')
omp_dep = dependency('openmp')
threads_dep = dependency('threads')
cjson_dep = dependency('libcjson')
png_dep = dependency('libpng')
# Texture images (PNG, JPEG; later HDR) are read by stb_image, as Debian's
# libstb builds it.
stb_dep = dependency('stb')
# Only OpenEXR's C library (OpenEXRCore) is used; the pkg-config file also
# names the C++ libraries, so take its include paths and link Core alone.
exr_dep = declare_dependency(
  dependencies : [dependency('OpenEXR').partial_dependency(compile_args : true),
                  cc.find_library('OpenEXRCore-3_1')])

embree_dep = cc.find_library('embree3', required : get_option('embree'),
  has_headers : ['embree3/rtcore.h'])
if get_option('native')
  add_project_arguments('-march=native', language : 'c')
endif
if get_option('fuzz')
  # Coverage for libFuzzer in every object, so the parsers guide it.
  add_project_arguments('-fsanitize=fuzzer-no-link', language : 'c')
endif

inc = include_directories('include', 'src')

core_sources = files(
  'src/accel/accel.c',
  'src/accel/auto.c',
  'src/accel/bvh.c',
  'src/accel/bvh_lbvh.c',
  'src/accel/bvh_median.c',
  'src/accel/bvh_sah.c',
  'src/accel/bvh_sbvh.c',
  'src/accel/bvh_spatial.c',
  'src/accel/bvh_tree.c',
  'src/accel/grid.c',
  'src/accel/items.c',
  'src/accel/kdtree.c',
  'src/accel/mesh_aabb.c',
  'src/accel/morton.c',
  'src/accel/naive.c',
  'src/accel/prim.c',
  'src/accel/reuse.c',
  'src/accel/top.c',
  'src/accel/two_level.c',
  'src/api/rtlab.c',
  'src/api/settings.c',
  'src/api/stats.c',
  'src/camera/camera.c',
  'src/geometry/clip.c',
  'src/image/exr.c',
  'src/image/image.c',
  'src/image/png.c',
  'src/image/read.c',
  'src/image/tonemap.c',
  'src/integrators/integrator.c',
  'src/integrators/normals.c',
  'src/integrators/path.c',
  'src/integrators/whitted.c',
  'src/lights/area.c',
  'src/lights/directional.c',
  'src/lights/emitter.c',
  'src/lights/environment.c',
  'src/lights/light.c',
  'src/lights/point.c',
  'src/lights/spot.c',
  'src/materials/blinn_phong.c',
  'src/materials/conductor.c',
  'src/materials/dielectric.c',
  'src/materials/lobes.c',
  'src/materials/material.c',
  'src/materials/mirror.c',
  'src/materials/phong.c',
  'src/materials/torrance_sparrow.c',
  'src/math/mat4.c',
  'src/parse/brdfs.c',
  'src/parse/file_cache.c',
  'src/parse/json_read.c',
  'src/parse/objects.c',
  'src/parse/ply.c',
  'src/parse/scene_json.c',
  'src/parse/textures.c',
  'src/parse/transforms.c',
  'src/parse/unsupported.c',
  'src/render/bench.c',
  'src/render/adaptive.c',
  'src/render/context.c',
  'src/render/heatmap.c',
  'src/render/milestones.c',
  'src/render/pixels.c',
  'src/render/render.c',
  'src/render/tiles.c',
  'src/render/trace.c',
  'src/render/queue.c',
  'src/render/rays.c',
  'src/render/wavefront.c',
  'src/sample/distribution.c',
  'src/sample/halton.c',
  'src/sample/independent.c',
  'src/sample/permute.c',
  'src/sample/sampler.c',
  'src/sample/sobol.c',
  'src/sample/strata.c',
  'src/sample/stratified.c',
  'src/scene/geometry.c',
  'src/scene/scene.c',
  'src/textures/checkerboard.c',
  'src/textures/decal.c',
  'src/textures/image.c',
  'src/textures/mipmap.c',
  'src/textures/perlin.c',
  'src/textures/texture.c',
  'src/util/alloc.c',
  'src/util/cpu.c',
  'src/util/error.c',
  'src/util/file.c',
)

# The double core (precision double) is the same sources compiled with
# rtl_real = double, less what has float kernels only and the routing into
# itself (api/precision.c).
double_sources = core_sources
core_sources += files('src/api/precision.c')

core_deps = [m_dep, omp_dep, threads_dep, cjson_dep, png_dep, stb_dep, exr_dep]
core_args = ['-DRTLAB_BUILDING_LIBRARY', '-DRTL_VERSION_STRING="@0@"'.format(meson.project_version())]
if not get_option('stats')
  core_args += '-DRTL_STATS=0'
endif
core_args += '-DRTL_BUILD_INFO="buildtype=@0@ native=@1@"'.format(get_option('buildtype'), get_option('native'))
double_args = core_args
# bvh-wide's kernels are x86-64 SIMD, chosen at run time from the CPU.
if host_machine.cpu_family() == 'x86_64'
  core_sources += files('src/accel/bvh_wide.c', 'src/accel/bvh_wide_kernels.c', 'src/accel/bvh_wide_sbvh.c',
                       'src/accel/bvh_wide_q.c')
  core_args += '-DRTL_HAVE_WIDE'
endif
if embree_dep.found()
  core_sources += files('src/accel/embree.c')
  core_deps += embree_dep
  core_args += '-DRTL_HAVE_EMBREE'
endif

# The direct light's lanes, compiled without errno for the maths and
# without traps, which change no value but let GCC vectorise their square
# roots and divisions (src/integrators/direct_lanes.c); one archive for
# each core.
lanes_sources = files('src/integrators/direct_lanes.c')
lanes_args = ['-fno-math-errno', '-fno-trapping-math']
double_names = ['-DRTL_DOUBLE', '-include', meson.current_source_dir() / 'src/api/double_names.h']
lanes_double = static_library('rtlab_lanes_double', lanes_sources,
  include_directories : inc,
  c_args : double_args + double_names + lanes_args,
  gnu_symbol_visibility : 'hidden',
  pic : true)
lanes = static_library('rtlab_lanes', lanes_sources,
  include_directories : inc,
  c_args : core_args + lanes_args,
  gnu_symbol_visibility : 'hidden',
  pic : true)

# The double core: its public functions renamed rtld_* (a header forced
# into every file), so that both libraries live in one process.
double_core = static_library('rtlab_core_double', double_sources,
  include_directories : inc,
  dependencies : [m_dep, omp_dep, threads_dep, cjson_dep, png_dep, stb_dep, exr_dep],
  c_args : double_args + double_names,
  link_whole : lanes_double,
  gnu_symbol_visibility : 'hidden',
  pic : true)
librtlab_double = shared_library('rtlab_double',
  link_whole : double_core,
  dependencies : [m_dep, omp_dep, threads_dep, cjson_dep, png_dep, stb_dep, exr_dep],
  version : meson.project_version(),
  install : true)

# Everything is compiled once into a static archive: the shared library
# exports only the RTL_API functions of rtlab.h, while the unit tests link
# the archive and reach the internal modules directly.
core = static_library('rtlab_core', core_sources,
  include_directories : inc,
  dependencies : core_deps,
  c_args : core_args,
  link_whole : lanes,
  gnu_symbol_visibility : 'hidden',
  pic : true)

librtlab = shared_library('rtlab',
  link_whole : core,
  link_with : librtlab_double,
  dependencies : core_deps,
  version : meson.project_version(),
  install : true)
install_headers('include/rtlab.h')

core_dep = declare_dependency(link_with : [core, librtlab_double], include_directories : inc,
  dependencies : core_deps)
rtlab_dep = declare_dependency(link_with : librtlab, include_directories : include_directories('include'))

rtlab_exe = executable('rtlab', 'src/cli/main.c', 'src/cli/scene_args.c', 'src/cli/video.c',
  dependencies : [rtlab_dep, threads_dep],
  # --dask hands the run to this checkout's Python harness.
  c_args : ['-DRTLAB_PYTHON="/usr/bin/python3"',
            '-DRTLAB_PYTHON_DIR="@0@"'.format(meson.project_source_root() / 'python')],
  install : true,
  install_rpath : get_option('prefix') / get_option('libdir'))

# The Python harness (python/rtlab) installs beside the library when
# Debian's python3 has what it imports; `python3 -m rtlab.ablate` also runs
# straight from the checkout (see README).
py = import('python').find_installation('/usr/bin/python3', modules : ['numpy', 'OpenImageIO'], required : false)
if py.found()
  py.install_sources(files(
    'python/rtlab/__init__.py', 'python/rtlab/_lib.py', 'python/rtlab/ablate.py', 'python/rtlab/cheapest.py',
    'python/rtlab/compare.py', 'python/rtlab/config.py', 'python/rtlab/converge.py', 'python/rtlab/distributed.py',
    'python/rtlab/errors.py', 'python/rtlab/milestones.py', 'python/rtlab/report.py', 'python/rtlab/results.py',
    'python/rtlab/scene.py', 'python/rtlab/stability.py', 'python/rtlab/sweep.py', 'python/rtlab/table.py'),
    subdir : 'rtlab')
  py.install_sources(files('python/rtlab/templates/report.html'), subdir : 'rtlab/templates')
  configure_file(input : 'python/rtlab/_installed.py.in', output : '_installed.py',
    configuration : {'LIBDIR' : get_option('prefix') / get_option('libdir')},
    install_dir : py.get_install_dir() / 'rtlab')
  configure_file(input : 'python/rtlab-ablate.in', output : 'rtlab-ablate',
    configuration : {'PYTHON' : py.full_path()},
    install_dir : get_option('bindir'), install_mode : 'rwxr-xr-x')
endif

summary({'python harness' : py.found(), 'embree accelerator' : embree_dep.found(), 'native CPU' : get_option('native'),
         'statistics' : get_option('stats')}, section : 'rtlab')

subdir('tests')
