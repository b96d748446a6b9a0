/*
 * Feedthrough (Feedthrough3): one input and one output of every FMI 3 type,
 * plus a Float64 array of 3 elements. For every pair
 *
 *     <T>_out = <T>_in
 *
 * recomputed whenever an input is set, so it holds in Initialization Mode,
 * right after fmi3Set<T> and after each step. Strings and binaries are
 * copied: the FMU owns every value it returns. The start values probe the
 * limits of each type (e.g. Int64 -2^53-1, UInt64 2^64-1, Int8 -128).
 */
#include "../model.h"

typedef struct {
    float f32_in, f32_out;
    double f64_in, f64_out;
    int8_t i8_in, i8_out;
    uint8_t u8_in, u8_out;
    int16_t i16_in, i16_out;
    uint16_t u16_in, u16_out;
    int32_t i32_in, i32_out;
    uint32_t u32_in, u32_out;
    int64_t i64_in, i64_out;
    uint64_t u64_in, u64_out;
    bool b_in, b_out;
    char *s_in, *s_out;
    Bytes bin_in, bin_out;
    int64_t e_in, e_out;
    double arr_in[3], arr_out[3];
} Model;

#define PAIR(vr, T, VT, field)                                  \
    VAR(vr, #T "_in", VT, ROLE_INPUT, field##_in),              \
    VAR((vr) + 1, #T "_out", VT, ROLE_OUTPUT, field##_out)

const VarDef model_vars[] = {
    TIME_VAR(0),
    PAIR(1, Float32, VT_FLOAT32, f32),
    PAIR(3, Float64, VT_FLOAT64, f64),
    PAIR(5, Int8, VT_INT8, i8),
    PAIR(7, UInt8, VT_UINT8, u8),
    PAIR(9, Int16, VT_INT16, i16),
    PAIR(11, UInt16, VT_UINT16, u16),
    PAIR(13, Int32, VT_INT32, i32),
    PAIR(15, UInt32, VT_UINT32, u32),
    PAIR(17, Int64, VT_INT64, i64),
    PAIR(19, UInt64, VT_UINT64, u64),
    PAIR(21, Boolean, VT_BOOLEAN, b),
    PAIR(23, String, VT_STRING, s),
    PAIR(25, Binary, VT_BINARY, bin),
    PAIR(27, Enumeration, VT_ENUM, e),
    ARRAY(29, "Float64_array_in", VT_FLOAT64, ROLE_INPUT, arr_in, 3),
    ARRAY(30, "Float64_array_out", VT_FLOAT64, ROLE_OUTPUT, arr_out, 3),
};
MODEL_TABLE_END

void model_calculate(const ModelCtx *ctx, void *p) {
    Model *m = p;
    (void)ctx;
    m->f32_out = m->f32_in;
    m->f64_out = m->f64_in;
    m->i8_out = m->i8_in;
    m->u8_out = m->u8_in;
    m->i16_out = m->i16_in;
    m->u16_out = m->u16_in;
    m->i32_out = m->i32_in;
    m->u32_out = m->u32_in;
    m->i64_out = m->i64_in;
    m->u64_out = m->u64_in;
    m->b_out = m->b_in;
    m->e_out = m->e_in;
    for (int i = 0; i < 3; i++) m->arr_out[i] = m->arr_in[i];
    /* on out of memory the old output stays (and strings stay non-NULL) */
    mimic_set_string(&m->s_out, m->s_in);
    mimic_set_bytes(&m->bin_out, m->bin_in.data, m->bin_in.size);
}

void model_start(void *p) {
    static const uint8_t bin_start[] = {0x0a, 0x0b};
    Model *m = p;
    m->f32_in = 3.4028234663852886e38f; /* FLT_MAX */
    m->f64_in = 1.7976931348623157e308; /* DBL_MAX */
    m->i8_in = INT8_MIN;
    m->u8_in = UINT8_MAX;
    m->i16_in = INT16_MIN;
    m->u16_in = UINT16_MAX;
    m->i32_in = INT32_MIN;
    m->u32_in = UINT32_MAX;
    m->i64_in = -9007199254740993LL; /* -(2^53 + 1): not representable as a double */
    m->u64_in = UINT64_MAX;
    m->b_in = true;
    mimic_set_string(&m->s_in, "hello");
    mimic_set_bytes(&m->bin_in, bin_start, sizeof bin_start);
    m->e_in = 3;
    m->arr_in[0] = 0.1;
    m->arr_in[1] = -2.5;
    m->arr_in[2] = 1e300;
    ModelCtx none = {0};
    model_calculate(&none, m);
}

StepResult model_step(const ModelCtx *ctx, void *p, double h, double *t_reached) {
    (void)ctx, (void)p, (void)h, (void)t_reached;
    return STEP_OK; /* outputs follow inputs (model_calculate runs after the step) */
}
