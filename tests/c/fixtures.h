/* Small scenes written to a temporary folder, for tests that go through
 * the public API. Each test builds one from parts so that it shows only
 * what it changes. */
#ifndef RTL_TEST_FIXTURES_H
#define RTL_TEST_FIXTURES_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define CAMERA_BODY                                                                                      \
    "{\"_id\": \"1\", \"Position\": \"0 0 0\", \"Gaze\": \"0 0 -1\", \"Up\": \"0 1 0\","                  \
    " \"NearPlane\": \"-1 1 -1 1\", \"NearDistance\": \"1\", \"ImageResolution\": \"8 8\","             \
    " \"ImageName\": \"t.png\"}"
#define CAMERA_OK "\"Camera\": " CAMERA_BODY
#define MATERIALS_OK                                                                                     \
    "\"Material\": {\"_id\": \"1\", \"AmbientReflectance\": \"1 1 1\", \"DiffuseReflectance\": \"1 1 1\"," \
    " \"SpecularReflectance\": \"1 1 1\", \"PhongExponent\": \"1\"}"
#define VERTICES_OK "\"_data\": \"-1 -1 -2 1 -1 -2 0 1 -2 0 -5 0\""
#define MESH_BODY "{\"Material\": \"1\", \"Faces\": {\"_data\": \"1 2 3\"}}"
#define OBJECTS_OK "\"Mesh\": " MESH_BODY

/* A fresh folder for one test's files. */
static inline const char *fixture_dir(void)
{
    static char dir[64];
    snprintf(dir, sizeof dir, "/tmp/rtlab-test-XXXXXX");
    if (!mkdtemp(dir))
        abort();
    return dir;
}

static inline const char *fixture_write(const char *dir, const char *name, const void *data, size_t size)
{
    static char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    if (!f || fwrite(data, 1, size, f) != size)
        abort();
    fclose(f);
    return path;
}

#define LIGHTS_OK                                                                                        \
    "\"AmbientLight\": \"25 25 25\", \"PointLight\": {\"Position\": \"0 0 0\", \"Intensity\": \"1000 1000 1000\"}"

/* Writes a scene from its parts; returns its path (static buffer). */
static inline const char *fixture_scene_lit(const char *camera, const char *lights, const char *materials,
                                            const char *vertices, const char *objects)
{
    static char text[16384];
    snprintf(text, sizeof text,
             "{\"Scene\": {\"BackgroundColor\": \"10 20 30\", \"Cameras\": {%s}, \"Lights\": {%s},"
             " \"Materials\": {%s}, \"VertexData\": {%s}, \"Objects\": {%s}}}",
             camera, lights, materials, vertices, objects);
    return fixture_write(fixture_dir(), "scene.json", text, strlen(text));
}

static inline const char *fixture_scene(const char *camera, const char *materials, const char *vertices,
                                        const char *objects)
{
    return fixture_scene_lit(camera, LIGHTS_OK, materials, vertices, objects);
}

#endif
