/* The frames of a run assembled into a video by Debian's ffmpeg (rtlab
 * --video): found before anything renders, run without a shell, written
 * beside the target and renamed into place, so that a failed or
 * interrupted assembly leaves an existing video as it was. */
#ifndef RTL_CLI_VIDEO_H
#define RTL_CLI_VIDEO_H

#include <stddef.h>

/* 0 when path names a video rtlab can make (.mp4 or .gif) and ffmpeg is
 * on PATH; else 1, with the reason in err. */
int video_check(const char *path, char *err, size_t n);

/* Assembles frames (PNG paths, in order) at fps into path; 0 on success,
 * else 1 with the reason in err. */
int video_write(const char *path, char *const *frames, int nframes, double fps, char *err, size_t n);

#endif
