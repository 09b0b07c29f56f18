/* versionsort, asprintf: _GNU_SOURCE (the build defines it) */
#include "scene_args.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static int is_json(const struct dirent *e)
{
    size_t n = strlen(e->d_name);
    return e->d_name[0] != '.' && n > 5 && !strcmp(e->d_name + n - 5, ".json");
}

static int append(char ***list, int *n, int *cap, char *s)
{
    if (!s)
        return 0;
    if (*n + 2 > *cap) {
        int grown = *cap ? *cap * 2 : 16;
        char **l = realloc(*list, (size_t)grown * sizeof *l);
        if (!l) {
            free(s);
            return 0;
        }
        *list = l, *cap = grown;
    }
    (*list)[(*n)++] = s;
    (*list)[*n] = NULL;
    return 1;
}

/* The .json files of folder dir, in natural order, appended to list. */
static int append_folder(const char *dir, char ***list, int *n, int *cap, char *err, size_t errn)
{
    struct dirent **entries;
    int count = scandir(dir, &entries, is_json, versionsort);
    if (count < 0) {
        snprintf(err, errn, "%s: cannot read folder: %s", dir, strerror(errno));
        return 0;
    }
    int ok = count > 0;
    if (!ok)
        snprintf(err, errn, "%s: no .json scene in this folder", dir);
    size_t len = strlen(dir);
    const char *sep = len && dir[len - 1] == '/' ? "" : "/";
    for (int i = 0; i < count; i++) {
        char *path = NULL;
        if (ok && asprintf(&path, "%s%s%s", dir, sep, entries[i]->d_name) < 0)
            path = NULL;
        if (ok && !(ok = append(list, n, cap, path)))
            snprintf(err, errn, "out of memory for the scene list");
        free(entries[i]);
    }
    free(entries);
    return ok;
}

char **scene_args_expand(char *const *args, int nargs, int *n, char *err, size_t errn)
{
    char **list = NULL;
    int cap = 0, ok = 1;
    *n = 0;
    for (int i = 0; i < nargs && ok; i++) {
        struct stat sb;
        if (stat(args[i], &sb) == 0 && S_ISDIR(sb.st_mode))
            ok = append_folder(args[i], &list, n, &cap, err, errn);
        else if (!(ok = append(&list, n, &cap, strdup(args[i]))))
            snprintf(err, errn, "out of memory for the scene list");
    }
    if (!ok) {
        scene_args_free(list);
        return NULL;
    }
    return list;
}

void scene_args_free(char **list)
{
    for (int i = 0; list && list[i]; i++)
        free(list[i]);
    free(list);
}
