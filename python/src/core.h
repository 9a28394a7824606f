/* The internal interface of rocketgym._core's files: core.c (module table, import, shared
 * conversions), py_model.c, py_env.c, py_vec.c and py_policy.c (one type each). */
#ifndef RG_PYTHON_CORE_H
#define RG_PYTHON_CORE_H

#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
/* One numpy C-API table for every file of the module: core.c fills it (import_array). */
#define PY_ARRAY_UNIQUE_SYMBOL rg_core_ARRAY_API
#ifndef RG_CORE_IMPORT_ARRAY
#define NO_IMPORT_ARRAY
#endif
#include <numpy/arrayobject.h>

#include "rocketgym/agents.h"
#include "rocketgym/env.h"
#include "rocketgym/error.h"
#include "rocketgym/model.h"
#include "rocketgym/vec.h"
#include "rocketgym/version.h"
#ifdef RG_HAVE_RENDER
#include "rocketgym/render.h"
#endif

/* The exception classes of rocketgym._errors, fetched at import. */
extern PyObject *E_base, *E_config, *E_action, *E_arg, *E_state;

/* Interned info keys, in rg_info order. */
enum {
    K_ALT,
    K_MAXALT,
    K_TIME,
    K_TILT,
    K_BOUND,
    K_CEILING,
    K_HORIZON,
    K_RETURN,
    K_FIRED,
    K_STEPS,
    K_FAILURE,
    K_EPISODES,
    K_N
};
extern PyObject *keys[K_N];
/* The vector env's end-of-episode info keys and their "_key" masks (Gymnasium's convention). */
enum { F_RETURN, F_BOUND, F_CEILING, F_MAXALT, F_FAILURE, F_STEPS, F_N };
extern PyObject *final_keys[F_N], *final_masks[F_N];

extern PyTypeObject ModelType, EnvType, VecType, PolicyType;

/* Raises cls (or the class the code implies when cls is NULL) with the library's message in err
 * when it wrote one, else "what: rg_strerror(code)". Returns NULL. */
PyObject *fail(int code, const char *err, const char *what, PyObject *cls);
/* Converts a Python integer to uint64 (0 <= v < 2^64), raising OverflowError/TypeError. */
int to_u64(PyObject *o, uint64_t *out);
PyObject *info_dict(const rg_info *in);
/* A contiguous array of dtype and n elements from o, or NULL with an exception set. */
PyArrayObject *as_array(PyObject *o, int type, npy_intp n, const char *what);
#ifdef RG_HAVE_RENDER
/* Draws frame f (filled with rc == 0 by rg_frame_of_env or rg_frame_of_vec) into a new array. */
PyObject *render_frame(int rc, const rg_frame *f, int width, int height);
#endif

/* A new Model object owning m (freed here on failure). */
PyObject *model_wrap(rg_model *m);
/* The rg_model of a Model object, or NULL with TypeError. */
const rg_model *model_of(PyObject *o);

/* The module functions of py_model.c and py_policy.c. */
PyObject *mod_model_load(PyObject *mod, PyObject *arg);
PyObject *mod_model_parse(PyObject *mod, PyObject *args);
PyObject *mod_policy_load(PyObject *mod, PyObject *args);
PyObject *mod_policy_baseline(PyObject *mod, PyObject *args);
PyObject *mod_policy_linear(PyObject *mod, PyObject *args);
PyObject *mod_evaluate(PyObject *mod, PyObject *args);

#endif
