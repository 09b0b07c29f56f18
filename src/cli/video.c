#include "video.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static const char *extension(const char *path)
{
    const char *dot = strrchr(path, '.');
    return dot && !strchr(dot, '/') ? dot + 1 : "";
}

static int on_path(const char *exe)
{
    const char *path = getenv("PATH");
    char dir[PATH_MAX + 64];
    for (const char *p = path ? path : ""; *p;) {
        size_t len = strcspn(p, ":");
        if (len && len < PATH_MAX && snprintf(dir, sizeof dir, "%.*s/%s", (int)len, p, exe) < (int)sizeof dir &&
            access(dir, X_OK) == 0)
            return 1;
        p += len + (p[len] == ':');
    }
    return 0;
}

int video_check(const char *path, char *err, size_t n)
{
    const char *ext = extension(path);
    if (strcmp(ext, "mp4") && strcmp(ext, "gif")) {
        snprintf(err, n, "--video: '%s' is not an .mp4 or .gif file", path);
        return 1;
    }
    if (!on_path("ffmpeg")) {
        snprintf(err, n, "--video: ffmpeg is not installed (Debian: apt install ffmpeg); nothing was rendered");
        return 1;
    }
    return 0;
}

/* Links the frames as NAME/frame-00000.png ... in a fresh folder, the
 * numbered input ffmpeg reads. */
static int link_frames(const char *dir, char *const *frames, int nframes, char *err, size_t n)
{
    char link[PATH_MAX], target[PATH_MAX];
    for (int i = 0; i < nframes; i++) {
        if (!realpath(frames[i], target) || snprintf(link, sizeof link, "%s/frame-%05d.png", dir, i) >= (int)sizeof link ||
            symlink(target, link) != 0) {
            snprintf(err, n, "--video: %s: %s", frames[i], strerror(errno));
            return 1;
        }
    }
    return 0;
}

static void remove_frames(const char *dir, int nframes)
{
    char link[PATH_MAX];
    for (int i = 0; i < nframes; i++)
        if (snprintf(link, sizeof link, "%s/frame-%05d.png", dir, i) < (int)sizeof link)
            unlink(link);
    rmdir(dir);
}

/* ffmpeg with argv, without a shell; its exit status. */
static int run(char *const *argv)
{
    pid_t pid = fork();
    if (pid == 0) {
        execvp(argv[0], argv);
        _exit(127);
    }
    int status = 0;
    if (pid < 0 || waitpid(pid, &status, 0) < 0)
        return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int video_write(const char *path, char *const *frames, int nframes, double fps, char *err, size_t n)
{
    char dir[PATH_MAX], input[PATH_MAX + 32], part[PATH_MAX], rate[32];
    if (snprintf(dir, sizeof dir, "%s.frames-XXXXXX", path) >= (int)sizeof dir || !mkdtemp(dir) ||
        snprintf(part, sizeof part, "%s.part", path) >= (int)sizeof part) {
        snprintf(err, n, "--video: %s: cannot make a folder beside it: %s", path, strerror(errno));
        return 1;
    }
    int failed = link_frames(dir, frames, nframes, err, n);
    snprintf(input, sizeof input, "%s/frame-%%05d.png", dir);
    snprintf(rate, sizeof rate, "%g", fps);
    const int gif = !strcmp(extension(path), "gif");
    /* H.264 wants even sides and 4:2:0 for players to show it. */
    char *mp4[] = {"ffmpeg", "-y", "-loglevel", "error", "-framerate", rate, "-i", input, "-vf",
                   "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p", "-f", "mp4", part, NULL};
    char *gifv[] = {"ffmpeg", "-y", "-loglevel", "error", "-framerate", rate, "-i", input, "-f", "gif", part, NULL};
    if (!failed) {
        int rc = run(gif ? gifv : mp4);
        if (rc != 0) {
            snprintf(err, n, "--video: ffmpeg failed (exit %d) making %s", rc, path);
            failed = 1;
        } else if (rename(part, path) != 0) {
            snprintf(err, n, "--video: %s: %s", path, strerror(errno));
            failed = 1;
        }
    }
    if (failed)
        unlink(part);
    remove_frames(dir, nframes);
    return failed;
}
