/* The scene arguments of a run: files as given, and each folder replaced
 * by the .json files in it, in natural order (frame9 before frame10), so
 * that `rtlab anim/` renders an animation's frames whether or not their
 * numbers are padded. */
#ifndef RTL_CLI_SCENE_ARGS_H
#define RTL_CLI_SCENE_ARGS_H

#include <stddef.h>

/* The expanded list (NULL-terminated, malloc'ed; free with
 * scene_args_free) and its length in *n; NULL with the reason in err when
 * a folder cannot be read or holds no .json file. */
char **scene_args_expand(char *const *args, int nargs, int *n, char *err, size_t errn);

void scene_args_free(char **list);

#endif
