/* rocketgym._core: the CPython extension over the library's public C API (include/rocketgym/).
 *
 * It builds observations, info dicts and numpy arrays in C, so a step costs one call. The Python
 * modules (rocketgym.env, rocketgym.vector, rocketgym.agents) hold the Gymnasium contract; these
 * files only convert. Every library error becomes the rocketgym._errors exception the Python
 * side documents: ConfigError, InvalidActionError, InvalidArgumentError, StateError or
 * RocketGymError, each with the library's code. This file holds the module table, the import
 * (PyInit__core) and the conversions the types share (core.h); one file per type: py_model.c,
 * py_env.c, py_vec.c, py_policy.c. */
#define RG_CORE_IMPORT_ARRAY
#include "core.h"

#include <string.h>

PyObject *E_base, *E_config, *E_action, *E_arg, *E_state;

static const char *const key_names[K_N] = {"altitude", "max_altitude",   "time",  "tilt",  "bound",   "ceiling",
                                           "horizon",  "episode_return", "fired", "steps", "failure", "episodes"};
PyObject *keys[K_N];
PyObject *final_keys[F_N], *final_masks[F_N];

PyObject *fail(int code, const char *err, const char *what, PyObject *cls)
{
    if (!cls)
        cls = code == RG_ESTATE ? E_state : code == RG_ERANGE ? E_action : code == RG_EINVAL ? E_arg : E_base;
    PyObject *msg = err && err[0] ? PyUnicode_DecodeUTF8(err, (Py_ssize_t)strlen(err), "replace")
                                  : PyUnicode_FromFormat("%s: %s", what, rg_strerror(code));
    if (!msg)
        return NULL;
    /* OSError(msg, code) would read the code as an errno: an OSError gets the message alone. */
    PyObject *exc = cls == PyExc_OSError ? PyObject_CallFunctionObjArgs(cls, msg, NULL)
                                         : PyObject_CallFunction(cls, "Oi", msg, code);
    Py_DECREF(msg);
    if (exc) {
        PyErr_SetObject(cls, exc);
        Py_DECREF(exc);
    }
    return NULL;
}

int to_u64(PyObject *o, uint64_t *out)
{
    PyObject *i = PyNumber_Index(o);
    if (!i)
        return -1;
    unsigned long long v = PyLong_AsUnsignedLongLong(i);
    Py_DECREF(i);
    if (v == (unsigned long long)-1 && PyErr_Occurred())
        return -1;
    *out = (uint64_t)v;
    return 0;
}

PyObject *info_dict(const rg_info *in)
{
    PyObject *d = PyDict_New();
    if (!d)
        return NULL;
    PyObject *v[K_N] = {
        PyFloat_FromDouble(in->altitude), PyFloat_FromDouble(in->max_altitude),   PyFloat_FromDouble(in->time),
        PyFloat_FromDouble(in->tilt),     PyFloat_FromDouble(in->bound),          PyFloat_FromDouble(in->ceiling),
        PyFloat_FromDouble(in->horizon),  PyFloat_FromDouble(in->episode_return), PyLong_FromUnsignedLong(in->fired),
        PyLong_FromLong(in->steps),       PyLong_FromLong(in->failure),           PyLong_FromLong(in->episodes)};
    int ok = 1;
    for (int k = 0; k < K_N; k++) {
        if (!v[k] || PyDict_SetItem(d, keys[k], v[k]) < 0)
            ok = 0;
        Py_XDECREF(v[k]);
    }
    if (!ok) {
        Py_DECREF(d);
        return NULL;
    }
    return d;
}

PyArrayObject *as_array(PyObject *o, int type, npy_intp n, const char *what)
{
    PyArrayObject *a = (PyArrayObject *)PyArray_FROMANY(o, type, 1, 1, NPY_ARRAY_IN_ARRAY);
    if (!a)
        return NULL;
    if (PyArray_SIZE(a) != n) {
        PyErr_Format(E_arg, "%s must have %zd elements, got %zd", what, (Py_ssize_t)n, (Py_ssize_t)PyArray_SIZE(a));
        Py_DECREF(a);
        return NULL;
    }
    return a;
}

#ifdef RG_HAVE_RENDER
/* A new (height, width, 3) uint8 array, or NULL with an exception set. */
static PyArrayObject *frame_array(int width, int height)
{
    if (width < RG_RENDER_MIN_SIZE || width > RG_RENDER_MAX_SIZE || height < RG_RENDER_MIN_SIZE ||
        height > RG_RENDER_MAX_SIZE) {
        PyErr_Format(E_arg, "render size %dx%d: width and height must be %d to %d pixels", width, height,
                     RG_RENDER_MIN_SIZE, RG_RENDER_MAX_SIZE);
        return NULL;
    }
    npy_intp d3[3] = {height, width, 3};
    return (PyArrayObject *)PyArray_SimpleNew(3, d3, NPY_UINT8);
}

PyObject *render_frame(int rc, const rg_frame *f, int width, int height)
{
    if (rc == RG_ESTATE)
        return PyErr_Format(E_state, "render() before reset(): call reset() first");
    if (rc)
        return fail(rc, NULL, "render", NULL);
    PyArrayObject *a = frame_array(width, height);
    if (!a)
        return NULL;
    char err[RG_ERRLEN] = "";
    if ((rc = rg_render_frame(f, PyArray_DATA(a), width, height, err, sizeof err))) {
        Py_DECREF(a);
        return fail(rc, err, "rg_render_frame", NULL);
    }
    return (PyObject *)a;
}
#endif

static PyObject *mod_eval_seed(PyObject *mod, PyObject *args)
{
    (void)mod;
    PyObject *seed_o;
    long long j;
    if (!PyArg_ParseTuple(args, "OL", &seed_o, &j))
        return NULL;
    uint64_t seed;
    if (to_u64(seed_o, &seed))
        return NULL;
    return PyLong_FromUnsignedLongLong(rg_eval_seed(seed, (int64_t)j));
}

static PyObject *mod_failure_name(PyObject *mod, PyObject *arg)
{
    (void)mod;
    long f = PyLong_AsLong(arg);
    if (f == -1 && PyErr_Occurred())
        return NULL;
    return PyUnicode_FromString(rg_failure_name((int)f));
}

/* ladder() -> [(name, config, gym_id, summary, continuous, continuous_id)]: the task ladder
 * (rg_ladder_rung), easiest first; the continuous form's two None where a rung has none. */
static PyObject *mod_ladder(PyObject *mod, PyObject *noargs)
{
    (void)mod;
    (void)noargs;
    PyObject *list = PyList_New(0);
    const rg_rung *r;
    for (int i = 0; list && (r = rg_ladder_rung(i)); i++) {
        PyObject *t =
            Py_BuildValue("(sssszz)", r->name, r->config, r->gym_id, r->summary, r->continuous, r->continuous_id);
        if (!t || PyList_Append(list, t) < 0)
            Py_CLEAR(list);
        Py_XDECREF(t);
    }
    return list;
}

static PyObject *mod_strerror(PyObject *mod, PyObject *arg)
{
    (void)mod;
    long c = PyLong_AsLong(arg);
    if (c == -1 && PyErr_Occurred())
        return NULL;
    return PyUnicode_FromString(rg_strerror((int)c));
}

static PyObject *mod_version(PyObject *mod, PyObject *unused)
{
    (void)mod;
    (void)unused;
    return PyUnicode_FromString(rg_version());
}

static PyMethodDef module_methods[] = {
    {"model_load", mod_model_load, METH_O, "model_load(spec: bytes) -> Model"},
    {"model_parse", mod_model_parse, METH_VARARGS, "model_parse(text: bytes, name: bytes) -> Model"},
    {"policy_load", mod_policy_load, METH_VARARGS, "policy_load(path: bytes, model or None) -> Policy"},
    {"policy_baseline", mod_policy_baseline, METH_VARARGS, "policy_baseline(model, name) -> Policy"},
    {"policy_linear", mod_policy_linear, METH_VARARGS, "policy_linear(model, weights, mean, std) -> Policy"},
    {"evaluate", mod_evaluate, METH_VARARGS, "evaluate(policy, model, episodes, seed, threads, returns) -> dict"},
    {"eval_seed", mod_eval_seed, METH_VARARGS, "eval_seed(seed, j) -> int"},
    {"failure_name", mod_failure_name, METH_O, "The name of a failure code."},
    {"ladder", mod_ladder, METH_NOARGS,
     "ladder() -> [(name, config, gym_id, summary, continuous, continuous_id)], easiest first"},
    {"strerror", mod_strerror, METH_O, "The text of an error code."},
    {"version", mod_version, METH_NOARGS, "The library's version, MAJOR.MINOR.PATCH."},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module_def = {
    PyModuleDef_HEAD_INIT, "_core", "rocketgym's C extension.", -1, module_methods, NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__core(void);
PyMODINIT_FUNC PyInit__core(void)
{
    import_array();
    PyObject *errors = PyImport_ImportModule("rocketgym._errors");
    if (!errors)
        return NULL;
    E_base = PyObject_GetAttrString(errors, "RocketGymError");
    E_config = PyObject_GetAttrString(errors, "ConfigError");
    E_action = PyObject_GetAttrString(errors, "InvalidActionError");
    E_arg = PyObject_GetAttrString(errors, "InvalidArgumentError");
    E_state = PyObject_GetAttrString(errors, "StateError");
    Py_DECREF(errors);
    if (!E_base || !E_config || !E_action || !E_arg || !E_state)
        return NULL;
    for (int k = 0; k < K_N; k++)
        if (!(keys[k] = PyUnicode_InternFromString(key_names[k])))
            return NULL;
    static const char *const fk[F_N] = {"episode_return", "bound", "ceiling", "max_altitude", "failure", "steps"};
    static const char *const fm[F_N] = {"_episode_return", "_bound", "_ceiling", "_max_altitude", "_failure", "_steps"};
    for (int k = 0; k < F_N; k++)
        if (!(final_keys[k] = PyUnicode_InternFromString(fk[k])) ||
            !(final_masks[k] = PyUnicode_InternFromString(fm[k])))
            return NULL;
    if (PyType_Ready(&ModelType) < 0 || PyType_Ready(&EnvType) < 0 || PyType_Ready(&VecType) < 0 ||
        PyType_Ready(&PolicyType) < 0)
        return NULL;
    PyObject *m = PyModule_Create(&module_def);
    if (!m)
        return NULL;
    PyObject *builtins = PyList_New(0); // BUILTINS: the embedded configs' names, in the library's order
    for (int i = 0; builtins && rg_builtin_name(i); i++) {
        PyObject *name = PyUnicode_FromString(rg_builtin_name(i));
        if (!name || PyList_Append(builtins, name) < 0)
            Py_CLEAR(builtins);
        Py_XDECREF(name);
    }
    PyObject *names = builtins ? PyList_AsTuple(builtins) : NULL;
    Py_XDECREF(builtins);
    if (!names || PyModule_AddObject(m, "BUILTINS", names) < 0) {
        Py_XDECREF(names);
        Py_DECREF(m);
        return NULL;
    }
    if (PyModule_AddObjectRef(m, "Model", (PyObject *)&ModelType) < 0 ||
        PyModule_AddObjectRef(m, "Env", (PyObject *)&EnvType) < 0 ||
        PyModule_AddObjectRef(m, "Vec", (PyObject *)&VecType) < 0 ||
        PyModule_AddObjectRef(m, "Policy", (PyObject *)&PolicyType) < 0 ||
        PyModule_AddIntConstant(m, "SNAPSHOT_SIZE", (long)rg_snapshot_size()) < 0 ||
        PyModule_AddIntConstant(m, "MAX_VEC_ENVS", RG_MAX_VEC_ENVS) < 0 ||
        PyModule_AddIntConstant(m, "MAX_THREADS", RG_MAX_THREADS) < 0 ||
        PyModule_AddStringConstant(m, "VERSION", RG_VERSION_STRING) < 0 ||
#ifdef RG_HAVE_RENDER
        PyModule_AddIntConstant(m, "HAVE_RENDER", 1) < 0) {
#else
        PyModule_AddIntConstant(m, "HAVE_RENDER", 0) < 0) {
#endif
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
