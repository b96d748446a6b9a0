/* common.c -- see common.h. */
#include "common.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const VarDef *mimic_find(uint32_t vr) {
    for (size_t i = 0; i < model_nvars; i++)
        if (model_vars[i].vr == vr) return &model_vars[i];
    return NULL;
}

void *mimic_field(void *m, const VarDef *v) { return (char *)m + v->offset; }

bool mimic_settable(const VarDef *v, Phase phase) {
    switch (v->role) {
    case ROLE_PARAMETER:
    case ROLE_STATE_OUTPUT:
        return phase == PHASE_INSTANTIATED || phase == PHASE_INITIALIZATION;
    case ROLE_TUNABLE:
    case ROLE_INPUT:
        return phase == PHASE_INSTANTIATED || phase == PHASE_INITIALIZATION || phase == PHASE_STEP;
    default:
        return false; /* independent variable, calculated outputs */
    }
}

const char *mimic_type_name(VarType t) {
    static const char *names[] = {"Float32", "Float64", "Int8",   "UInt8",   "Int16",
                                  "UInt16",  "Int32",   "UInt32", "Int64",   "UInt64",
                                  "Boolean", "String",  "Binary", "Enumeration"};
    return names[t];
}

const char *mimic_role_name(VarRole r) {
    static const char *names[] = {"the independent variable", "a fixed parameter",
                                  "a tunable parameter", "an input", "a calculated output",
                                  "an output with initial=\"exact\""};
    return names[r];
}

bool mimic_set_string(char **dst, const char *src) {
    size_t n = strlen(src) + 1;
    char *copy = malloc(n);
    if (!copy) return false;
    memcpy(copy, src, n);
    free(*dst);
    *dst = copy;
    return true;
}

bool mimic_set_bytes(Bytes *dst, const uint8_t *src, size_t size) {
    uint8_t *copy = NULL;
    if (size > 0) {
        copy = malloc(size);
        if (!copy) return false;
        memcpy(copy, src, size);
    }
    free(dst->data);
    dst->data = copy;
    dst->size = size;
    return true;
}

/* ---- owned memory inside the model struct ------------------------------ */

/* Zero every owned pointer of m (after a shallow copy) without freeing. */
static void forget_owned(void *m) {
    for (size_t i = 0; i < model_nvars; i++) {
        const VarDef *v = &model_vars[i];
        if (v->type == VT_STRING) memset(mimic_field(m, v), 0, v->count * sizeof(char *));
        if (v->type == VT_BINARY) memset(mimic_field(m, v), 0, v->count * sizeof(Bytes));
    }
}

static void free_owned(void *m) {
    for (size_t i = 0; i < model_nvars; i++) {
        const VarDef *v = &model_vars[i];
        for (size_t k = 0; k < v->count; k++) {
            if (v->type == VT_STRING) free(((char **)mimic_field(m, v))[k]);
            if (v->type == VT_BINARY) free(((Bytes *)mimic_field(m, v))[k].data);
        }
    }
    forget_owned(m);
}

/* Every string must be non-NULL (model_start might have run out of memory). */
static bool strings_present(void *m) {
    for (size_t i = 0; i < model_nvars; i++) {
        const VarDef *v = &model_vars[i];
        for (size_t k = 0; v->type == VT_STRING && k < v->count; k++)
            if (((char **)mimic_field(m, v))[k] == NULL) return false;
    }
    return true;
}

void *mimic_model_new(void) {
    void *m = calloc(1, model_size);
    if (!m) return NULL;
    model_start(m);
    if (!strings_present(m)) {
        mimic_model_free(m);
        return NULL;
    }
    return m;
}

void mimic_model_free(void *m) {
    if (!m) return;
    free_owned(m);
    free(m);
}

void *mimic_model_clone(const void *src) {
    void *m = malloc(model_size);
    if (!m) return NULL;
    memcpy(m, src, model_size);
    forget_owned(m);
    for (size_t i = 0; i < model_nvars; i++) {
        const VarDef *v = &model_vars[i];
        for (size_t k = 0; k < v->count; k++) {
            bool ok = true;
            if (v->type == VT_STRING)
                ok = mimic_set_string(&((char **)mimic_field(m, v))[k],
                                      ((char *const *)mimic_field((void *)src, v))[k]);
            if (v->type == VT_BINARY) {
                const Bytes *b = &((const Bytes *)mimic_field((void *)src, v))[k];
                ok = mimic_set_bytes(&((Bytes *)mimic_field(m, v))[k], b->data, b->size);
            }
            if (!ok) {
                mimic_model_free(m);
                return NULL;
            }
        }
    }
    return m;
}

/* ---- FMU states -------------------------------------------------------- */

Snapshot *mimic_snapshot_new(double time, int32_t mode, uint32_t flags, const void *m) {
    Snapshot *s = calloc(1, sizeof(Snapshot));
    if (!s) return NULL;
    s->time = time;
    s->mode = mode;
    s->flags = flags;
    s->m = mimic_model_clone(m);
    if (!s->m) {
        free(s);
        return NULL;
    }
    return s;
}

void mimic_snapshot_free(Snapshot *s) {
    if (!s) return;
    mimic_model_free(s->m);
    free(s);
}

/* Layout (host byte order): magic[8] model_size:u64 token_hash:u64 time:f64
 * mode:i32 flags:u32 model struct (owned pointers zeroed), then for every
 * string/binary element in table order: length:u64 bytes[length]. */
static const char MAGIC[8] = {'M', 'I', 'M', 'I', 'C', 'S', 'T', '1'};
#define HEADER_SIZE (8 + 8 + 8 + 8 + 4 + 4)

static uint64_t token_hash(void) { /* FNV-1a of the instantiation token */
    uint64_t h = 1469598103934665603ull;
    for (const char *p = MIMIC_TOKEN; *p; p++) h = (h ^ (uint8_t)*p) * 1099511628211ull;
    return h;
}

/* Visit every owned element: its data and length. */
typedef void (*OwnedVisitor)(const uint8_t *data, size_t len, void *arg);
static void visit_owned(void *m, OwnedVisitor f, void *arg) {
    for (size_t i = 0; i < model_nvars; i++) {
        const VarDef *v = &model_vars[i];
        for (size_t k = 0; k < v->count; k++) {
            if (v->type == VT_STRING) {
                const char *str = ((char **)mimic_field(m, v))[k];
                f((const uint8_t *)str, strlen(str), arg);
            }
            if (v->type == VT_BINARY) {
                const Bytes *b = &((Bytes *)mimic_field(m, v))[k];
                f(b->data, b->size, arg);
            }
        }
    }
}

static void add_size(const uint8_t *data, size_t len, void *arg) {
    (void)data;
    *(size_t *)arg += 8 + len;
}

size_t mimic_serialized_size(const Snapshot *s) {
    size_t n = HEADER_SIZE + model_size;
    visit_owned(s->m, add_size, &n);
    return n;
}

static void put(uint8_t **p, const void *src, size_t n) {
    if (n) memcpy(*p, src, n);
    *p += n;
}

static void put_owned(const uint8_t *data, size_t len, void *arg) {
    uint64_t l = len;
    put(arg, &l, 8);
    put(arg, data, len);
}

void mimic_serialize(const Snapshot *s, uint8_t *out) {
    uint8_t *p = out;
    uint64_t size = model_size, hash = token_hash();
    put(&p, MAGIC, 8);
    put(&p, &size, 8);
    put(&p, &hash, 8);
    put(&p, &s->time, 8);
    put(&p, &s->mode, 4);
    put(&p, &s->flags, 4);
    uint8_t *body = p;
    put(&p, s->m, model_size);
    forget_owned(body); /* no pointers in the serialized bytes */
    visit_owned(s->m, put_owned, &p);
}

Snapshot *mimic_deserialize(const uint8_t *in, size_t size, const char **why) {
    uint64_t msize, hash;
    if (size < HEADER_SIZE + model_size || memcmp(in, MAGIC, 8) != 0) {
        *why = "not a serialized state of a mimic test FMU";
        return NULL;
    }
    memcpy(&msize, in + 8, 8);
    memcpy(&hash, in + 16, 8);
    if (msize != model_size || hash != token_hash()) {
        *why = "the serialized state belongs to another model";
        return NULL;
    }
    Snapshot *s = calloc(1, sizeof(Snapshot));
    void *m = malloc(model_size);
    if (!s || !m) {
        free(s);
        free(m);
        *why = "out of memory";
        return NULL;
    }
    memcpy(&s->time, in + 24, 8);
    memcpy(&s->mode, in + 32, 4);
    memcpy(&s->flags, in + 36, 4);
    memcpy(m, in + HEADER_SIZE, model_size);
    forget_owned(m);
    s->m = m;
    size_t pos = HEADER_SIZE + model_size;
    for (size_t i = 0; i < model_nvars; i++) {
        const VarDef *v = &model_vars[i];
        for (size_t k = 0; k < v->count && (v->type == VT_STRING || v->type == VT_BINARY); k++) {
            uint64_t len;
            bool ok = size - pos >= 8;
            if (ok) {
                memcpy(&len, in + pos, 8);
                pos += 8;
                ok = len <= size - pos;
            }
            if (ok && v->type == VT_STRING) {
                char *str = malloc(len + 1);
                ok = str != NULL;
                if (ok) {
                    memcpy(str, in + pos, len);
                    str[len] = '\0';
                    ((char **)mimic_field(m, v))[k] = str;
                }
            } else if (ok) {
                ok = mimic_set_bytes(&((Bytes *)mimic_field(m, v))[k], in + pos, len);
            }
            if (!ok) {
                *why = "the serialized state is truncated or corrupt";
                mimic_snapshot_free(s); /* frees what was decoded so far */
                return NULL;
            }
            pos += len;
        }
    }
    if (pos != size) {
        *why = "the serialized state has trailing bytes";
        mimic_snapshot_free(s);
        return NULL;
    }
    return s;
}

void mimic_vformat(char *buf, size_t n, const char *fmt, va_list ap) {
    if (vsnprintf(buf, n, fmt, ap) < 0) buf[0] = '\0';
}
