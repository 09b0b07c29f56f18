/* Forced into every file of the double core (librtlab_double, -include):
 * its public functions are rtld_* so that they cannot clash with
 * librtlab's rtl_* in one process. librtlab calls them through
 * api/precision.c; a test checks that the double library exports no rtl_
 * name. */
#ifndef RTL_DOUBLE_NAMES_H
#define RTL_DOUBLE_NAMES_H

#define rtl_accel_count rtld_accel_count
#define rtl_accel_description rtld_accel_description
#define rtl_accel_name rtld_accel_name
#define rtl_bench rtld_bench
#define rtl_bug_count rtld_bug_count
#define rtl_bug_description rtld_bug_description
#define rtl_bug_name rtld_bug_name
#define rtl_build_info rtld_build_info
#define rtl_get_error rtld_get_error
#define rtl_get_error_message rtld_get_error_message
#define rtl_image_data rtld_image_data
#define rtl_image_height rtld_image_height
#define rtl_image_release rtld_image_release
#define rtl_image_render_ms rtld_image_render_ms
#define rtl_image_new rtld_image_new
#define rtl_image_nonfinite_samples rtld_image_nonfinite_samples
#define rtl_image_samples rtld_image_samples
#define rtl_image_variance rtld_image_variance
#define rtl_image_width rtld_image_width
#define rtl_image_write rtld_image_write
#define rtl_render rtld_render
#define rtl_render_heatmap rtld_render_heatmap
#define rtl_render_region rtld_render_region
#define rtl_scene_accel_note rtld_scene_accel_note
#define rtl_scene_area_light_count rtld_scene_area_light_count
#define rtl_scene_build_ms rtld_scene_build_ms
#define rtl_scene_camera_count rtld_scene_camera_count
#define rtl_scene_camera_find rtld_scene_camera_find
#define rtl_scene_camera_height rtld_scene_camera_height
#define rtl_scene_camera_samples rtld_scene_camera_samples
#define rtl_scene_camera_id rtld_scene_camera_id
#define rtl_scene_camera_image_name rtld_scene_camera_image_name
#define rtl_scene_camera_width rtld_scene_camera_width
#define rtl_scene_cancel rtld_scene_cancel
#define rtl_scene_commit rtld_scene_commit
#define rtl_scene_layout_ms rtld_scene_layout_ms
#define rtl_scene_load rtld_scene_load
#define rtl_scene_load_next rtld_scene_load_next
#define rtl_scene_max_recursion_depth rtld_scene_max_recursion_depth
#define rtl_scene_parse_ms rtld_scene_parse_ms
#define rtl_scene_ply_saved_ms rtld_scene_ply_saved_ms
#define rtl_scene_primitive_count rtld_scene_primitive_count
#define rtl_scene_progress rtld_scene_progress
#define rtl_scene_release rtld_scene_release
#define rtl_scene_reused rtld_scene_reused
#define rtl_scene_reused_ms rtld_scene_reused_ms
#define rtl_scene_stat_count rtld_scene_stat_count
#define rtl_scene_stat_name rtld_scene_stat_name
#define rtl_scene_stat_value rtld_scene_stat_value
#define rtl_scene_unsupported rtld_scene_unsupported
#define rtl_scene_unsupported_count rtld_scene_unsupported_count
#define rtl_settings_get rtld_settings_get
#define rtl_settings_new rtld_settings_new
#define rtl_settings_release rtld_settings_release
#define rtl_settings_set rtld_settings_set
#define rtl_sampler_count rtld_sampler_count
#define rtl_sampler_description rtld_sampler_description
#define rtl_sampler_name rtld_sampler_name
#define rtl_stage_count rtld_stage_count
#define rtl_stage_description rtld_stage_description
#define rtl_stage_name rtld_stage_name
#define rtl_version rtld_version

#endif
