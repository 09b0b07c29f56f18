#include "integrators/integrator.h"

#include <string.h>

/* Every integrator; the first is the default. */
static const rtl_integrator *const integrators[] = {&rtl_integrator_whitted, &rtl_integrator_path, &rtl_integrator_normals};

int rtl_integrator_type_count(void) { return (int)(sizeof integrators / sizeof integrators[0]); }

const rtl_integrator *rtl_integrator_at(int i) { return i >= 0 && i < rtl_integrator_type_count() ? integrators[i] : NULL; }

const rtl_integrator *rtl_integrator_find(const char *name)
{
    for (int i = 0; i < rtl_integrator_type_count(); i++)
        if (!strcmp(integrators[i]->name, name))
            return integrators[i];
    return NULL;
}

const rtl_integrator *rtl_integrator_default(void) { return integrators[0]; }
