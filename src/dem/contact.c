/*
 * contact.c - the registry of contact laws.  Each law lives in its own file,
 * contact_<name>.c, which defines `const dem_contact_law dem_law_<name>`;
 * adding a law is that file and one line of DEM_CONTACT_LAWS below.  The
 * "known:" messages, dem_contact_law_name and so the job schema's enum of
 * dem.contact_law (checked by a test) all come from this list.
 */
#include "dem_internal.h"

#include <stdio.h>
#include <string.h>

/* The laws, the default first, one line each. */
#define DEM_CONTACT_LAWS(X)                                                                        \
    X(hertz)                                                                                       \
    X(hooke)                                                                                       \
    /* end of the list */

#define DEM_LAW_DECLARE(name) extern const dem_contact_law dem_law_##name;
DEM_CONTACT_LAWS(DEM_LAW_DECLARE)
#define DEM_LAW_ENTRY(name) &dem_law_##name,
static const dem_contact_law *const kLaws[] = {DEM_CONTACT_LAWS(DEM_LAW_ENTRY)};
#define NLAWS (sizeof kLaws / sizeof kLaws[0])

/* Names that saved states (dem_world_save) of earlier builds carry. */
static const struct {
    const char *old, *name;
} kFormer[] = {{"hertz_history", "hertz"}};

const dem_contact_law *dem_contact_law_find(const char *name)
{
    if (!name)
        return kLaws[0];
    for (size_t i = 0; i < sizeof kFormer / sizeof *kFormer; i++)
        if (strcmp(kFormer[i].old, name) == 0)
            name = kFormer[i].name;
    for (size_t i = 0; i < NLAWS; i++)
        if (strcmp(kLaws[i]->name, name) == 0)
            return kLaws[i];
    return NULL;
}

const char *dem_contact_law_name(size_t i)
{
    return i < NLAWS ? kLaws[i]->name : NULL;
}

const char *dem_contact_law_list(char *buf, size_t size)
{
    size_t len = 0;
    if (size)
        buf[0] = '\0';
    for (size_t i = 0; i < NLAWS && len < size; i++)
        len += (size_t)snprintf(buf + len, size - len, "%s%s", i ? ", " : "", kLaws[i]->name);
    return buf;
}
