/* rocketgym._core: the CPython extension over the library's public C API (include/rocketgym/).
 *
 * It builds observations, info dicts and numpy arrays in C, so a step costs one call. The Python
 * modules (rocketgym.env, rocketgym.vector, rocketgym.agents) hold the Gymnasium contract; this
 * file only converts. Every library error becomes the rocketgym._errors exception the Python
 * side documents: ConfigError, InvalidActionError, InvalidArgumentError, StateError or
 * RocketGymError, each with the library's code. */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#include <string.h>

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
static PyObject *E_base, *E_config, *E_action, *E_arg, *E_state;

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
static const char *const key_names[K_N] = {"altitude", "max_altitude",   "time",  "tilt",  "bound",   "ceiling",
                                           "horizon",  "episode_return", "fired", "steps", "failure", "episodes"};
static PyObject *keys[K_N];
/* The vector env's end-of-episode info keys and their "_key" masks (Gymnasium's convention). */
enum { F_RETURN, F_BOUND, F_CEILING, F_MAXALT, F_FAILURE, F_STEPS, F_N };
static PyObject *final_keys[F_N], *final_masks[F_N];

/* Raises cls (or the class the code implies when cls is NULL) with the library's message in err
 * when it wrote one, else "what: rg_strerror(code)". Returns NULL. */
static PyObject *fail(int code, const char *err, const char *what, PyObject *cls)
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

/* Converts a Python integer to uint64 (0 <= v < 2^64), raising OverflowError/TypeError. */
static int to_u64(PyObject *o, uint64_t *out)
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

static PyObject *info_dict(const rg_info *in)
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

/* ---- Model ------------------------------------------------------------------------------ */

typedef struct {
    PyObject_HEAD rg_model *m; // owned
} ModelObject;

static PyTypeObject ModelType;

static void Model_dealloc(ModelObject *self)
{
    rg_model_free(self->m);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

/* A new Model object owning m (freed here on failure). */
static PyObject *model_wrap(rg_model *m)
{
    ModelObject *o = PyObject_New(ModelObject, &ModelType);
    if (!o) {
        rg_model_free(m);
        return NULL;
    }
    o->m = m;
    return (PyObject *)o;
}

/* model_load(spec: bytes) -> Model: a path or "builtin:NAME". */
static PyObject *mod_model_load(PyObject *mod, PyObject *arg)
{
    (void)mod;
    if (!PyBytes_Check(arg))
        return PyErr_Format(PyExc_TypeError, "model_load needs bytes");
    char err[RG_ERRLEN] = "";
    rg_model *m = NULL;
    int rc = rg_model_load(PyBytes_AS_STRING(arg), &m, err, sizeof err);
    if (rc)
        return fail(rc, err, "config", E_config);
    return model_wrap(m);
}

/* model_parse(text: bytes, name: bytes) -> Model. */
static PyObject *mod_model_parse(PyObject *mod, PyObject *args)
{
    (void)mod;
    const char *text, *name;
    Py_ssize_t len;
    if (!PyArg_ParseTuple(args, "y#y", &text, &len, &name))
        return NULL;
    char err[RG_ERRLEN] = "";
    rg_model *m = NULL;
    int rc = rg_model_parse(text, (size_t)len, name, &m, err, sizeof err);
    if (rc)
        return fail(rc, err, "config", E_config);
    return model_wrap(m);
}

static PyObject *str_or_none(const char *s) { return s ? PyUnicode_FromString(s) : Py_NewRef(Py_None); }

/* A label or config text as str, bytes that are not UTF-8 kept as surrogates (os.fsdecode's way):
 * a path label need not be UTF-8. Python encodes it back with "surrogateescape". */
static PyObject *text_of(const char *s)
{
    return s ? PyUnicode_DecodeUTF8(s, (Py_ssize_t)strlen(s), "surrogateescape") : Py_NewRef(Py_None);
}

/* The names of the kinds of action space (RG_ACTION_*), as describe() reports them. */
static const char *const action_kinds[] = {[RG_ACTION_DISCRETE] = "discrete", [RG_ACTION_BOX] = "box"};

/* m's action space (rg_action_space) as a dict: kind, count, dims, and per dimension its name,
 * engine, low and high. */
static PyObject *action_space_dict(const rg_model *m)
{
    rg_action_space sp;
    if (rg_model_action_space(m, &sp) || sp.kind < 0 || sp.kind >= (int)(sizeof action_kinds / sizeof *action_kinds))
        return PyErr_Format(E_base, "the model's action space cannot be described");
    PyObject *names = PyTuple_New(sp.dims), *engines = PyTuple_New(sp.dims);
    PyObject *low = PyTuple_New(sp.dims), *high = PyTuple_New(sp.dims);
    if (!names || !engines || !low || !high)
        goto fail;
    for (int k = 0; k < sp.dims; k++) {
        PyTuple_SET_ITEM(names, k, str_or_none(sp.name[k]));
        PyTuple_SET_ITEM(engines, k, PyLong_FromLong(sp.engine[k]));
        PyTuple_SET_ITEM(low, k, PyFloat_FromDouble((double)sp.low[k]));
        PyTuple_SET_ITEM(high, k, PyFloat_FromDouble((double)sp.high[k]));
    }
    return Py_BuildValue("{s:s,s:i,s:i,s:N,s:N,s:N,s:N}", "kind", action_kinds[sp.kind], "count", (int)sp.count, "dims",
                         (int)sp.dims, "names", names, "engines", engines, "low", low, "high", high);
fail:
    Py_XDECREF(names);
    Py_XDECREF(engines);
    Py_XDECREF(low);
    Py_XDECREF(high);
    return NULL;
}

static PyObject *Model_describe(ModelObject *self, PyObject *unused)
{
    (void)unused;
    const rg_model *m = self->m;
    int d = rg_obs_size(m), ne = rg_model_engine_count(m);
    PyObject *names = PyTuple_New(d), *low = PyTuple_New(d), *high = PyTuple_New(d);
    PyObject *engines = PyTuple_New(ne), *action_space = action_space_dict(m);
    PyObject *label = text_of(rg_model_label(m)), *source = text_of(rg_model_source(m));
    if (!names || !low || !high || !engines || !action_space || !label || !source)
        goto fail;
    for (int i = 0; i < d; i++) {
        double lo, hi;
        rg_obs_bounds(m, i, &lo, &hi);
        PyTuple_SET_ITEM(names, i, str_or_none(rg_obs_name(m, i)));
        PyTuple_SET_ITEM(low, i, PyFloat_FromDouble(lo));
        PyTuple_SET_ITEM(high, i, PyFloat_FromDouble(hi));
    }
    for (int i = 0; i < ne; i++)
        PyTuple_SET_ITEM(engines, i, str_or_none(rg_model_engine_name(m, i)));
    return Py_BuildValue("{s:N,s:N,s:i,s:N,s:N,s:N,s:N,s:N,s:d,s:i,s:s}", "label", label, "source", source, "obs_size",
                         d, "obs_names", names, "obs_low", low, "obs_high", high, "engine_names", engines,
                         "action_space", action_space, "dt", rg_model_dt(m), "max_steps", (int)rg_model_max_steps(m),
                         "precision", rg_precision_name(rg_model_precision(m)));
fail:
    Py_XDECREF(names);
    Py_XDECREF(low);
    Py_XDECREF(high);
    Py_XDECREF(engines);
    Py_XDECREF(action_space);
    Py_XDECREF(label);
    Py_XDECREF(source);
    return NULL;
}

static PyMethodDef Model_methods[] = {
    {"describe", (PyCFunction)Model_describe, METH_NOARGS, "A dict of the model's spaces, names and texts."},
    {NULL, NULL, 0, NULL}};

static PyTypeObject ModelType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "rocketgym._core.Model",
    .tp_basicsize = sizeof(ModelObject),
    .tp_dealloc = (destructor)Model_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "A parsed config (rg_model); made by model_load or model_parse.",
    .tp_methods = Model_methods,
};

static const rg_model *model_of(PyObject *o)
{
    if (!PyObject_TypeCheck(o, &ModelType)) {
        PyErr_SetString(PyExc_TypeError, "expected a rocketgym._core.Model");
        return NULL;
    }
    return ((ModelObject *)o)->m;
}

/* ---- Env -------------------------------------------------------------------------------- */

typedef struct {
    PyObject_HEAD rg_env *env;
    PyObject *model;
    int obs_size;
    int actions;
    npy_intp dims[1];
    float obs[64];
} EnvObject;

static void Env_dealloc(EnvObject *self)
{
    rg_env_free(self->env);
    Py_XDECREF(self->model);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static PyObject *Env_new(PyTypeObject *type, PyObject *args, PyObject *kw)
{
    PyObject *model;
    static char *kwlist[] = {"model", NULL};
    if (!PyArg_ParseTupleAndKeywords(args, kw, "O", kwlist, &model))
        return NULL;
    const rg_model *m = model_of(model);
    if (!m)
        return NULL;
    if (rg_obs_size(m) > 64)
        return PyErr_Format(PyExc_ValueError, "observation of %d elements: more than this build holds", rg_obs_size(m));
    EnvObject *self = (EnvObject *)type->tp_alloc(type, 0);
    if (!self)
        return NULL;
    char err[RG_ERRLEN] = "";
    int rc = rg_env_create(m, &self->env, err, sizeof err);
    if (rc) {
        Py_DECREF(self);
        return fail(rc, err, "rg_env_create", NULL);
    }
    self->model = Py_NewRef(model);
    self->obs_size = rg_obs_size(m);
    rg_action_space space; // discrete (every model's): step() takes an int of [0, count)
    rg_model_action_space(m, &space);
    self->actions = space.count;
    self->dims[0] = self->obs_size;
    return (PyObject *)self;
}

static int env_open(EnvObject *self)
{
    if (self->env)
        return 0;
    PyErr_SetString(E_state, "the environment is closed");
    return -1;
}

static PyObject *obs_array(EnvObject *self)
{
    PyObject *a = PyArray_SimpleNew(1, self->dims, NPY_FLOAT32);
    if (a)
        memcpy(PyArray_DATA((PyArrayObject *)a), self->obs, (size_t)self->obs_size * sizeof(float));
    return a;
}

/* reset(seed) with seed an int seeds the environment; reset(None) continues its stream.
 * Returns (obs, info). */
static PyObject *Env_reset(EnvObject *self, PyObject *seed)
{
    if (env_open(self))
        return NULL;
    rg_info info;
    int rc;
    if (seed == Py_None) {
        rc = rg_env_reset_next(self->env, self->obs, &info);
    } else {
        uint64_t s;
        if (to_u64(seed, &s))
            return NULL;
        rc = rg_env_reset(self->env, s, self->obs, &info);
    }
    if (rc)
        return fail(rc, NULL, "rg_env_reset", NULL);
    PyObject *o = obs_array(self);
    PyObject *d = o ? info_dict(&info) : NULL;
    if (!d) {
        Py_XDECREF(o);
        return NULL;
    }
    return Py_BuildValue("(NN)", o, d);
}

/* step(action: int) -> (obs, reward, terminated, truncated, info). */
static PyObject *Env_step(EnvObject *self, PyObject *action)
{
    if (env_open(self))
        return NULL;
    int overflow = 0;
    long a = PyLong_AsLongAndOverflow(action, &overflow);
    if (a == -1 && PyErr_Occurred())
        return NULL;
    if (overflow)
        return PyErr_Format(E_action, "action %S is outside the action space Discrete(%d)", action, self->actions);
    if (a < 0 || a >= self->actions)
        return PyErr_Format(E_action, "action %ld is outside the action space Discrete(%d)", a, self->actions);
    float r;
    uint8_t te, tr;
    rg_info info;
    int32_t a32 = (int32_t)a;
    int rc = rg_env_step(self->env, &a32, self->obs, &r, &te, &tr, &info);
    if (rc == RG_ESTATE) {
        rg_info cur;
        return PyErr_Format(E_state,
                            rg_env_info(self->env, &cur)
                                ? "step() before reset(): call reset() first"
                                : "step() after the episode ended (terminated or truncated): call reset() first");
    }
    if (rc)
        return fail(rc, NULL, "rg_env_step", NULL);
    PyObject *o = obs_array(self);
    PyObject *d = o ? info_dict(&info) : NULL;
    if (!d) {
        Py_XDECREF(o);
        return NULL;
    }
    return Py_BuildValue("(NdNNN)", o, (double)r, PyBool_FromLong(te), PyBool_FromLong(tr), d);
}

static PyObject *Env_info(EnvObject *self, PyObject *unused)
{
    (void)unused;
    if (env_open(self))
        return NULL;
    rg_info info;
    int rc = rg_env_info(self->env, &info);
    return rc ? fail(rc, NULL, "rg_env_info", NULL) : info_dict(&info);
}

static PyObject *state_array(int rc, const double *st)
{
    if (rc)
        return fail(rc, NULL, "state", NULL);
    npy_intp n = RG_NSTATE;
    PyObject *a = PyArray_SimpleNew(1, &n, NPY_FLOAT64);
    if (a)
        memcpy(PyArray_DATA((PyArrayObject *)a), st, sizeof(double) * RG_NSTATE);
    return a;
}

static PyObject *Env_state(EnvObject *self, PyObject *unused)
{
    (void)unused;
    if (env_open(self))
        return NULL;
    double st[RG_NSTATE];
    return state_array(rg_env_state(self->env, st, NULL), st);
}

static PyObject *Env_snapshot(EnvObject *self, PyObject *unused)
{
    (void)unused;
    if (env_open(self))
        return NULL;
    PyObject *b = PyBytes_FromStringAndSize(NULL, (Py_ssize_t)rg_snapshot_size());
    if (!b)
        return NULL;
    int rc = rg_env_snapshot(self->env, PyBytes_AS_STRING(b), rg_snapshot_size());
    if (rc) {
        Py_DECREF(b);
        return fail(rc, NULL, "rg_env_snapshot", NULL);
    }
    return b;
}

static PyObject *Env_restore(EnvObject *self, PyObject *arg)
{
    if (env_open(self))
        return NULL;
    if (!PyBytes_Check(arg))
        return PyErr_Format(PyExc_TypeError, "restore needs bytes");
    int rc = rg_env_restore(self->env, PyBytes_AS_STRING(arg), (size_t)PyBytes_GET_SIZE(arg));
    if (rc)
        return fail(rc, NULL, "rg_env_restore", E_arg);
    Py_RETURN_NONE;
}

static PyObject *Env_close(EnvObject *self, PyObject *unused)
{
    (void)unused;
    rg_env_free(self->env);
    self->env = NULL;
    Py_RETURN_NONE;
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

/* Draws frame f (filled with rc == 0 by rg_frame_of_env or rg_frame_of_vec) into a new array. */
static PyObject *render_frame(int rc, const rg_frame *f, int width, int height)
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

/* render(width, height) -> (height, width, 3) uint8 frame of the current state. */
static PyObject *Env_render(EnvObject *self, PyObject *args)
{
    int width, height;
    if (!PyArg_ParseTuple(args, "ii", &width, &height) || env_open(self))
        return NULL;
    rg_frame f;
    return render_frame(rg_frame_of_env(self->env, &f), &f, width, height);
}
#endif

static PyMethodDef Env_methods[] = {
    {"reset", (PyCFunction)Env_reset, METH_O, "reset(seed or None) -> (obs, info)"},
    {"step", (PyCFunction)Env_step, METH_O, "step(action) -> (obs, reward, terminated, truncated, info)"},
    {"info", (PyCFunction)Env_info, METH_NOARGS, "The info of the last step or reset."},
    {"state", (PyCFunction)Env_state, METH_NOARGS, "The 12-element state, float64."},
    {"snapshot", (PyCFunction)Env_snapshot, METH_NOARGS, "The whole state as bytes (rg_env_snapshot)."},
    {"restore", (PyCFunction)Env_restore, METH_O, "Restores a snapshot (rg_env_restore)."},
    {"close", (PyCFunction)Env_close, METH_NOARGS, "Frees the environment."},
#ifdef RG_HAVE_RENDER
    {"render", (PyCFunction)Env_render, METH_VARARGS, "render(width, height) -> uint8 (height, width, 3)"},
#endif
    {NULL, NULL, 0, NULL}};

static PyTypeObject EnvType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "rocketgym._core.Env",
    .tp_basicsize = sizeof(EnvObject),
    .tp_dealloc = (destructor)Env_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "One environment (rg_env) of a Model.",
    .tp_methods = Env_methods,
    .tp_new = Env_new,
};

/* ---- Vec -------------------------------------------------------------------------------- */

typedef struct {
    PyObject_HEAD rg_vec *v;
    PyObject *model;
    int n, obs_size;
    // Persistent numpy buffers the library writes (owned by this object).
    PyArrayObject *actions, *obs, *rewards, *terminated, *truncated;
    /* Held by every method that touches v or the buffers: steps release the GIL, so without it
     * two threads could step one vector at once, or one free it under another's step. */
    PyThread_type_lock lock;
} VecObject;

/* Takes self->lock, waiting for another thread's call on this vector to end. The wait releases
 * the GIL: the thread holding the lock may need the GIL to finish its call. */
static void vec_lock(VecObject *self)
{
    if (PyThread_acquire_lock(self->lock, NOWAIT_LOCK))
        return;
    Py_BEGIN_ALLOW_THREADS PyThread_acquire_lock(self->lock, WAIT_LOCK);
    Py_END_ALLOW_THREADS
}

static void vec_unlock(VecObject *self) { PyThread_release_lock(self->lock); }

static void Vec_dealloc(VecObject *self)
{
    if (self->lock) // no call can be in progress: each holds a reference
        PyThread_free_lock(self->lock);
    rg_vec_free(self->v);
    Py_XDECREF(self->model);
    Py_XDECREF(self->actions);
    Py_XDECREF(self->obs);
    Py_XDECREF(self->rewards);
    Py_XDECREF(self->terminated);
    Py_XDECREF(self->truncated);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static PyObject *Vec_new(PyTypeObject *type, PyObject *args, PyObject *kw)
{
    PyObject *model;
    int n, threads;
    static char *kwlist[] = {"model", "num_envs", "num_threads", NULL};
    if (!PyArg_ParseTupleAndKeywords(args, kw, "Oii", kwlist, &model, &n, &threads))
        return NULL;
    const rg_model *m = model_of(model);
    if (!m)
        return NULL;
    VecObject *self = (VecObject *)type->tp_alloc(type, 0);
    if (!self)
        return NULL;
    if (!(self->lock = PyThread_allocate_lock())) {
        Py_DECREF(self);
        return PyErr_NoMemory();
    }
    char err[RG_ERRLEN] = "";
    int rc = rg_vec_create(m, n, threads, &self->v, err, sizeof err);
    if (rc) {
        Py_DECREF(self);
        return fail(rc, err, "rg_vec_create", NULL);
    }
    self->model = Py_NewRef(model);
    self->n = n;
    self->obs_size = rg_obs_size(m);
    npy_intp d1[1] = {n}, d2[2] = {n, self->obs_size};
    self->actions = (PyArrayObject *)PyArray_ZEROS(1, d1, NPY_INT32, 0);
    self->obs = (PyArrayObject *)PyArray_ZEROS(2, d2, NPY_FLOAT32, 0);
    self->rewards = (PyArrayObject *)PyArray_ZEROS(1, d1, NPY_FLOAT32, 0);
    // bool is one byte holding 0 or 1, what the library writes to its uint8 flags.
    self->terminated = (PyArrayObject *)PyArray_ZEROS(1, d1, NPY_BOOL, 0);
    self->truncated = (PyArrayObject *)PyArray_ZEROS(1, d1, NPY_BOOL, 0);
    if (!self->actions || !self->obs || !self->rewards || !self->terminated || !self->truncated) {
        Py_DECREF(self);
        return NULL;
    }
    return (PyObject *)self;
}

static int vec_open(VecObject *self)
{
    if (self->v)
        return 0;
    PyErr_SetString(E_state, "the vector environment is closed");
    return -1;
}

static PyObject *Vec_buffers(VecObject *self, PyObject *unused)
{
    (void)unused;
    return Py_BuildValue("(OOOOO)", self->actions, self->obs, self->rewards, self->terminated, self->truncated);
}

/* A contiguous array of dtype and n elements from o, or NULL with an exception set. */
static PyArrayObject *as_array(PyObject *o, int type, npy_intp n, const char *what)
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

/* reset(seeds uint64[n] or None, seeded bool[n] or None, mask bool[n] or None): rg_vec_reset_some;
 * with seeds None and seeded None: every selected environment continues its stream. */
static PyObject *vec_reset(VecObject *self, PyObject *args)
{
    PyObject *seeds_o, *seeded_o, *mask_o;
    if (!PyArg_ParseTuple(args, "OOO", &seeds_o, &seeded_o, &mask_o) || vec_open(self))
        return NULL;
    PyArrayObject *seeds = NULL, *seeded = NULL, *mask = NULL, *none = NULL;
    PyObject *result = NULL;
    if (seeds_o != Py_None && !(seeds = as_array(seeds_o, NPY_UINT64, self->n, "seeds")))
        goto done;
    if (seeded_o != Py_None && !(seeded = as_array(seeded_o, NPY_BOOL, self->n, "seeded")))
        goto done;
    if (mask_o != Py_None && !(mask = as_array(mask_o, NPY_BOOL, self->n, "reset_mask")))
        goto done;
    if (!seeds && !seeded) {
        npy_intp d1[1] = {self->n};
        if (!(none = (PyArrayObject *)PyArray_ZEROS(1, d1, NPY_BOOL, 0)))
            goto done;
    }
    int rc = rg_vec_reset_some(self->v, mask ? PyArray_DATA(mask) : NULL, seeds ? PyArray_DATA(seeds) : NULL,
                               seeded ? PyArray_DATA(seeded)
                               : none ? PyArray_DATA(none)
                                      : NULL,
                               PyArray_DATA(self->obs));
    if (rc == RG_ESTATE)
        PyErr_SetString(E_state, "reset: an environment that was never reset needs a seed");
    else if (rc)
        fail(rc, NULL, "rg_vec_reset", NULL);
    else
        result = Py_NewRef(Py_None);
done:
    Py_XDECREF(seeds);
    Py_XDECREF(seeded);
    Py_XDECREF(mask);
    Py_XDECREF(none);
    return result;
}

/* Fills the end-of-episode infos of the environments whose flags are set into a new dict (empty
 * when none ended): per key a float64 or int32 array of n and its "_key" bool mask. */
static PyObject *final_infos(VecObject *self)
{
    const npy_bool *te = PyArray_DATA(self->terminated), *tr = PyArray_DATA(self->truncated);
    int n = self->n, any = 0;
    for (int i = 0; i < n && !any; i++)
        any = te[i] | tr[i];
    PyObject *d = PyDict_New();
    if (!d || !any)
        return d;
    npy_intp d1[1] = {n};
    PyArrayObject *val[F_N], *mask = (PyArrayObject *)PyArray_ZEROS(1, d1, NPY_BOOL, 0);
    static const int types[F_N] = {NPY_FLOAT64, NPY_FLOAT64, NPY_FLOAT64, NPY_FLOAT64, NPY_INT32, NPY_INT32};
    int ok = mask != NULL;
    for (int k = 0; k < F_N; k++)
        ok &= (val[k] = (PyArrayObject *)PyArray_ZEROS(1, d1, types[k], 0)) != NULL;
    if (ok) {
        double *ret = PyArray_DATA(val[F_RETURN]), *bound = PyArray_DATA(val[F_BOUND]);
        double *ceiling = PyArray_DATA(val[F_CEILING]);
        double *alt = PyArray_DATA(val[F_MAXALT]);
        int32_t *failure = PyArray_DATA(val[F_FAILURE]), *steps = PyArray_DATA(val[F_STEPS]);
        npy_bool *mk = PyArray_DATA(mask);
        for (int i = 0; i < n; i++) {
            rg_info info;
            if (!(te[i] | tr[i]) || rg_vec_info(self->v, i, &info))
                continue;
            mk[i] = 1;
            ret[i] = info.episode_return;
            bound[i] = info.bound;
            ceiling[i] = info.ceiling;
            alt[i] = info.max_altitude;
            failure[i] = info.failure;
            steps[i] = info.steps;
        }
        for (int k = 0; k < F_N && ok; k++) {
            PyObject *m = k ? PyArray_NewCopy(mask, NPY_CORDER) : Py_NewRef(mask);
            ok = m && PyDict_SetItem(d, final_keys[k], (PyObject *)val[k]) == 0 &&
                 PyDict_SetItem(d, final_masks[k], m) == 0;
            Py_XDECREF(m);
        }
    }
    for (int k = 0; k < F_N; k++)
        Py_XDECREF(val[k]);
    Py_XDECREF(mask);
    if (!ok) {
        Py_DECREF(d);
        return NULL;
    }
    return d;
}

/* step() steps with the actions in the actions buffer; returns the infos dict. */
static PyObject *vec_step(VecObject *self, PyObject *unused)
{
    (void)unused;
    if (vec_open(self))
        return NULL;
    int rc;
    Py_BEGIN_ALLOW_THREADS rc =
        rg_vec_step(self->v, PyArray_DATA(self->actions), PyArray_DATA(self->obs), PyArray_DATA(self->rewards),
                    PyArray_DATA(self->terminated), PyArray_DATA(self->truncated));
    Py_END_ALLOW_THREADS if (rc == RG_ESTATE) return PyErr_Format(E_state, "step() before reset(): call reset() first");
    if (rc)
        return fail(rc, NULL, "rg_vec_step", NULL);
    return final_infos(self);
}

/* infos() -> dict of every environment's info fields, each an array of n. */
static PyObject *vec_infos(VecObject *self, PyObject *unused)
{
    (void)unused;
    if (vec_open(self))
        return NULL;
    npy_intp d1[1] = {self->n};
    PyArrayObject *a[K_N];
    int ok = 1;
    for (int k = 0; k < K_N; k++)
        ok &= (a[k] = (PyArrayObject *)PyArray_ZEROS(1, d1,
                                                     k < K_FIRED    ? NPY_FLOAT64
                                                     : k == K_FIRED ? NPY_UINT32
                                                                    : NPY_INT32,
                                                     0)) != NULL;
    PyObject *d = ok ? PyDict_New() : NULL;
    for (int i = 0; d && i < self->n; i++) {
        rg_info in;
        int rc = rg_vec_info(self->v, i, &in);
        if (rc) {
            Py_CLEAR(d);
            fail(rc, NULL, "rg_vec_info", NULL);
            break;
        }
        const double f[K_FIRED] = {in.altitude, in.max_altitude, in.time,    in.tilt,
                                   in.bound,    in.ceiling,      in.horizon, in.episode_return};
        for (int k = 0; k < K_FIRED; k++)
            ((double *)PyArray_DATA(a[k]))[i] = f[k];
        ((uint32_t *)PyArray_DATA(a[K_FIRED]))[i] = in.fired;
        ((int32_t *)PyArray_DATA(a[K_STEPS]))[i] = in.steps;
        ((int32_t *)PyArray_DATA(a[K_FAILURE]))[i] = in.failure;
        ((int32_t *)PyArray_DATA(a[K_EPISODES]))[i] = in.episodes;
    }
    for (int k = 0; k < K_N; k++) {
        if (d && PyDict_SetItem(d, keys[k], (PyObject *)a[k]) < 0)
            Py_CLEAR(d);
        Py_XDECREF(a[k]);
    }
    return d;
}

static PyObject *vec_states(VecObject *self, PyObject *unused)
{
    (void)unused;
    if (vec_open(self))
        return NULL;
    npy_intp d2[2] = {self->n, RG_NSTATE};
    PyArrayObject *a = (PyArrayObject *)PyArray_ZEROS(2, d2, NPY_FLOAT64, 0);
    for (int i = 0; a && i < self->n; i++) {
        int rc = rg_vec_state(self->v, i, (double *)PyArray_DATA(a) + (size_t)i * RG_NSTATE, NULL);
        if (rc) {
            Py_DECREF(a);
            return fail(rc, NULL, "rg_vec_state", NULL);
        }
    }
    return (PyObject *)a;
}

static PyObject *vec_set(VecObject *self, PyObject *args)
{
    int autoreset, max_steps;
    if (!PyArg_ParseTuple(args, "ii", &autoreset, &max_steps) || vec_open(self))
        return NULL;
    int rc = rg_vec_set_autoreset(self->v, autoreset);
    if (!rc)
        rc = rg_vec_set_max_steps(self->v, max_steps);
    if (rc)
        return fail(rc, NULL, "rg_vec_set", E_arg);
    Py_RETURN_NONE;
}

static PyObject *vec_threads(VecObject *self, PyObject *unused)
{
    (void)unused;
    return vec_open(self) ? NULL : PyLong_FromLong(rg_vec_threads(self->v));
}

/* snapshot() -> a list of n bytes (rg_vec_snapshot of each environment), None for an environment
 * never reset (restore() leaves that one as it is). */
static PyObject *vec_snapshot(VecObject *self, PyObject *unused)
{
    (void)unused;
    if (vec_open(self))
        return NULL;
    PyObject *list = PyList_New(self->n);
    for (int i = 0; list && i < self->n; i++) {
        PyObject *b = PyBytes_FromStringAndSize(NULL, (Py_ssize_t)rg_snapshot_size());
        int rc = b ? rg_vec_snapshot(self->v, i, PyBytes_AS_STRING(b), rg_snapshot_size()) : 0;
        if (rc == RG_ESTATE) {
            Py_SETREF(b, Py_NewRef(Py_None));
            rc = 0;
        }
        if (!b || rc) {
            Py_XDECREF(b);
            Py_DECREF(list);
            return b ? fail(rc, NULL, "rg_vec_snapshot", NULL) : NULL;
        }
        PyList_SET_ITEM(list, i, b);
    }
    return list;
}

static PyObject *vec_restore(VecObject *self, PyObject *list)
{
    if (vec_open(self))
        return NULL;
    if (!PyList_Check(list) || PyList_GET_SIZE(list) != self->n)
        return PyErr_Format(PyExc_TypeError, "restore needs a list of %d bytes", self->n);
    for (int i = 0; i < self->n; i++) {
        PyObject *b = PyList_GET_ITEM(list, i);
        if (b == Py_None)
            continue;
        if (!PyBytes_Check(b))
            return PyErr_Format(PyExc_TypeError, "restore needs a list of bytes or None");
        int rc = rg_vec_restore(self->v, i, PyBytes_AS_STRING(b), (size_t)PyBytes_GET_SIZE(b));
        if (rc)
            return fail(rc, NULL, "rg_vec_restore", E_arg);
    }
    Py_RETURN_NONE;
}

static PyObject *vec_close(VecObject *self, PyObject *unused)
{
    (void)unused;
    rg_vec *v = self->v;
    self->v = NULL;
    Py_BEGIN_ALLOW_THREADS rg_vec_free(v);
    Py_END_ALLOW_THREADS Py_RETURN_NONE;
}

#ifdef RG_HAVE_RENDER
/* render(i, width, height) -> (height, width, 3) uint8 frame of environment i. */
static PyObject *vec_render(VecObject *self, PyObject *args)
{
    int i, width, height;
    if (!PyArg_ParseTuple(args, "iii", &i, &width, &height) || vec_open(self))
        return NULL;
    if (i < 0 || i >= self->n)
        return PyErr_Format(E_arg, "render: environment %d of %d does not exist", i, self->n);
    rg_frame f;
    return render_frame(rg_frame_of_vec(self->v, i, &f), &f, width, height);
}
#endif

/* Vec_NAME: vec_NAME under the vector's lock (a call on a vector waits for the one in progress). */
#define VEC_LOCKED(name)                                        \
    static PyObject *Vec_##name(VecObject *self, PyObject *arg) \
    {                                                           \
        vec_lock(self);                                         \
        PyObject *result = vec_##name(self, arg);               \
        vec_unlock(self);                                       \
        return result;                                          \
    }
VEC_LOCKED(reset)
VEC_LOCKED(step)
VEC_LOCKED(infos)
VEC_LOCKED(states)
VEC_LOCKED(set)
VEC_LOCKED(threads)
VEC_LOCKED(snapshot)
VEC_LOCKED(restore)
VEC_LOCKED(close)
#ifdef RG_HAVE_RENDER
VEC_LOCKED(render)
#endif

static PyMethodDef Vec_methods[] = {
    {"buffers", (PyCFunction)Vec_buffers, METH_NOARGS, "(actions, obs, rewards, terminated, truncated) arrays."},
    {"reset", (PyCFunction)Vec_reset, METH_VARARGS, "reset(seeds, seeded, mask)"},
    {"step", (PyCFunction)Vec_step, METH_NOARGS, "Steps with the actions buffer; returns the final infos."},
    {"infos", (PyCFunction)Vec_infos, METH_NOARGS, "Every environment's info fields as arrays."},
    {"states", (PyCFunction)Vec_states, METH_NOARGS, "(n, 12) float64 states."},
    {"set", (PyCFunction)Vec_set, METH_VARARGS, "set(autoreset_mode, max_steps)"},
    {"threads", (PyCFunction)Vec_threads, METH_NOARGS, "Threads stepping."},
    {"snapshot", (PyCFunction)Vec_snapshot, METH_NOARGS, "Each environment's snapshot, a list of bytes."},
    {"restore", (PyCFunction)Vec_restore, METH_O, "Restores a list of snapshots."},
    {"close", (PyCFunction)Vec_close, METH_NOARGS, "Frees the vector and joins its threads."},
#ifdef RG_HAVE_RENDER
    {"render", (PyCFunction)Vec_render, METH_VARARGS, "render(i, width, height) -> uint8 (height, width, 3)"},
#endif
    {NULL, NULL, 0, NULL}};

static PyTypeObject VecType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "rocketgym._core.Vec",
    .tp_basicsize = sizeof(VecObject),
    .tp_dealloc = (destructor)Vec_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "num_envs environments (rg_vec) of a Model stepped together.",
    .tp_methods = Vec_methods,
    .tp_new = Vec_new,
};

/* ---- Policy ----------------------------------------------------------------------------- */

typedef struct {
    PyObject_HEAD rg_policy *p;
    PyObject *model; // the Model the policy acts in (a policy never owns its model)
    int obs_size;
} PolicyObject;

static PyTypeObject PolicyType;

static void Policy_dealloc(PolicyObject *self)
{
    rg_policy_free(self->p);
    Py_XDECREF(self->model);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static PyObject *policy_wrap(rg_policy *p, PyObject *model)
{
    PolicyObject *o = PyObject_New(PolicyObject, &PolicyType);
    if (!o) {
        rg_policy_free(p);
        return NULL;
    }
    o->p = p;
    o->model = model;
    Py_XINCREF(model);
    o->obs_size = rg_obs_size(rg_policy_model(p));
    return (PyObject *)o;
}

/* policy_load(path: bytes, model or None). */
static PyObject *mod_policy_load(PyObject *mod, PyObject *args)
{
    (void)mod;
    const char *path;
    PyObject *model;
    if (!PyArg_ParseTuple(args, "yO", &path, &model))
        return NULL;
    char err[RG_ERRLEN] = "";
    if (model == Py_None) { // the model of the file's embedded config
        rg_model *own = NULL;
        int rc = rg_policy_config(path, &own, err, sizeof err);
        if (rc)
            return fail(rc, err, "policy", E_config);
        if (!(model = model_wrap(own)))
            return NULL;
    } else {
        Py_INCREF(model);
    }
    const rg_model *m = model_of(model);
    rg_policy *p = NULL;
    int rc = m ? rg_policy_load(path, m, &p, err, sizeof err) : RG_OK;
    PyObject *result = !m ? NULL : rc ? fail(rc, err, "policy", E_config) : policy_wrap(p, model);
    Py_DECREF(model);
    return result;
}

/* policy_baseline(model, name: str). */
static PyObject *mod_policy_baseline(PyObject *mod, PyObject *args)
{
    (void)mod;
    PyObject *model;
    const char *name;
    if (!PyArg_ParseTuple(args, "Os", &model, &name))
        return NULL;
    const rg_model *m = model_of(model);
    if (!m)
        return NULL;
    char err[RG_ERRLEN] = "";
    rg_policy *p = NULL;
    int rc = rg_policy_baseline(m, name, &p, err, sizeof err);
    if (rc)
        return fail(rc, err, "baseline", E_config);
    return policy_wrap(p, model);
}

/* policy_linear(model, weights, mean, std): float64 arrays (bits x d, d, d). */
static PyObject *mod_policy_linear(PyObject *mod, PyObject *args)
{
    (void)mod;
    PyObject *model, *wo, *mo, *so;
    if (!PyArg_ParseTuple(args, "OOOO", &model, &wo, &mo, &so))
        return NULL;
    const rg_model *m = model_of(model);
    if (!m)
        return NULL;
    rg_action_space space;
    rg_model_action_space(m, &space);
    int d = rg_obs_size(m), bits = space.dims;
    PyArrayObject *w = (PyArrayObject *)PyArray_FROMANY(wo, NPY_FLOAT64, 0, 0, NPY_ARRAY_IN_ARRAY);
    PyArrayObject *mean = w ? as_array(mo, NPY_FLOAT64, d, "obs_mean") : NULL;
    PyArrayObject *std = mean ? as_array(so, NPY_FLOAT64, d, "obs_std") : NULL;
    PyObject *result = NULL;
    if (std) {
        if (PyArray_NDIM(w) != 2 || PyArray_DIM(w, 0) != bits || PyArray_DIM(w, 1) != d) {
            PyErr_Format(E_arg, "weights must have shape (%d, %d)", bits, d);
        } else {
            char err[RG_ERRLEN] = "";
            rg_policy *p = NULL;
            int rc = rg_policy_linear(m, PyArray_DATA(w), PyArray_DATA(mean), PyArray_DATA(std), &p, err, sizeof err);
            result = rc ? fail(rc, err, "rg_policy_linear", E_arg) : policy_wrap(p, model);
        }
    }
    Py_XDECREF(w);
    Py_XDECREF(mean);
    Py_XDECREF(std);
    return result;
}

/* act(obs float32 (d,) or (n, d), keys uint64 (n,), steps int32 (n,)) -> int32 array (n,). */
static PyObject *Policy_act(PolicyObject *self, PyObject *args)
{
    PyObject *oo, *ko, *so;
    if (!PyArg_ParseTuple(args, "OOO", &oo, &ko, &so))
        return NULL;
    PyArrayObject *obs = (PyArrayObject *)PyArray_FROMANY(oo, NPY_FLOAT32, 2, 2, NPY_ARRAY_IN_ARRAY);
    if (!obs)
        return NULL;
    npy_intp n = PyArray_DIM(obs, 0);
    PyArrayObject *k = NULL, *s = NULL, *out = NULL;
    if (PyArray_DIM(obs, 1) != self->obs_size) {
        PyErr_Format(E_arg, "obs must have shape (n, %d)", self->obs_size);
    } else if ((k = as_array(ko, NPY_UINT64, n, "episode_key")) && (s = as_array(so, NPY_INT32, n, "step")) &&
               (out = (PyArrayObject *)PyArray_SimpleNew(1, &n, NPY_INT32))) {
        const float *o = PyArray_DATA(obs);
        const uint64_t *kk = PyArray_DATA(k);
        const int32_t *ss = PyArray_DATA(s);
        int32_t *a = PyArray_DATA(out);
        for (npy_intp i = 0; i < n; i++)
            rg_policy_act(self->p, o + i * self->obs_size, kk[i], ss[i], &a[i]);
    }
    Py_DECREF(obs);
    Py_XDECREF(k);
    Py_XDECREF(s);
    return (PyObject *)out;
}

static PyObject *Policy_save(PolicyObject *self, PyObject *arg)
{
    if (!PyBytes_Check(arg))
        return PyErr_Format(PyExc_TypeError, "save needs a bytes path");
    char err[RG_ERRLEN] = "";
    int rc = rg_policy_save(self->p, PyBytes_AS_STRING(arg), err, sizeof err);
    if (rc)
        return fail(rc, err, "rg_policy_save", rc == RG_EIO ? PyExc_OSError : NULL);
    Py_RETURN_NONE;
}

static PyObject *Policy_kind(PolicyObject *self, PyObject *unused)
{
    (void)unused;
    return PyUnicode_FromString(rg_policy_kind(self->p));
}

/* model() -> the Model the policy acts in. */
static PyObject *Policy_model(PolicyObject *self, PyObject *unused)
{
    (void)unused;
    return Py_NewRef(self->model);
}

static PyMethodDef Policy_methods[] = {
    {"act", (PyCFunction)Policy_act, METH_VARARGS, "act(obs (n, d), keys (n,), steps (n,)) -> actions (n,)"},
    {"save", (PyCFunction)Policy_save, METH_O, "Writes the policy file (rg_policy_save)."},
    {"kind", (PyCFunction)Policy_kind, METH_NOARGS, "The policy's kind."},
    {"model", (PyCFunction)Policy_model, METH_NOARGS, "The Model the policy acts in."},
    {NULL, NULL, 0, NULL}};

static PyTypeObject PolicyType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "rocketgym._core.Policy",
    .tp_basicsize = sizeof(PolicyObject),
    .tp_dealloc = (destructor)Policy_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "A policy (rg_policy).",
    .tp_methods = Policy_methods,
};

/* evaluate(policy, model or None, episodes, seed, threads, returns float64 (episodes,) or None) -> dict. */
static PyObject *mod_evaluate(PyObject *mod, PyObject *args)
{
    (void)mod;
    PyObject *po, *model, *seed_o, *ro;
    int episodes, threads;
    if (!PyArg_ParseTuple(args, "OOiOiO", &po, &model, &episodes, &seed_o, &threads, &ro))
        return NULL;
    if (!PyObject_TypeCheck(po, &PolicyType))
        return PyErr_Format(PyExc_TypeError, "expected a rocketgym._core.Policy");
    PolicyObject *p = (PolicyObject *)po;
    const rg_model *m = rg_policy_model(p->p);
    if (model != Py_None && !(m = model_of(model)))
        return NULL;
    uint64_t seed;
    if (to_u64(seed_o, &seed))
        return NULL;
    double *rets = NULL;
    if (ro != Py_None) {
        if (!PyArray_Check(ro) || PyArray_TYPE((PyArrayObject *)ro) != NPY_FLOAT64 ||
            !PyArray_IS_C_CONTIGUOUS((PyArrayObject *)ro) || PyArray_SIZE((PyArrayObject *)ro) != episodes)
            return PyErr_Format(PyExc_TypeError, "returns must be a contiguous float64 array of episodes");
        rets = PyArray_DATA((PyArrayObject *)ro);
    }
    rg_eval_stats st;
    rg_eval_opts eo = RG_EVAL_OPTS_INIT;
    eo.threads = threads;
    eo.returns = rets;
    int rc;
    Py_BEGIN_ALLOW_THREADS rc = rg_evaluate(p->p, m, episodes, seed, &eo, &st);
    Py_END_ALLOW_THREADS if (rc) return fail(rc, NULL, "rg_evaluate", rc == RG_EMISMATCH ? E_arg : NULL);
    PyObject *d = PyDict_New();
    for (int i = 0; d && i < RG_EVAL_STATS_COUNT; i++) {
        PyObject *v = i == 0 ? PyLong_FromLong(st.episodes) : PyFloat_FromDouble(rg_eval_stats_value(&st, i));
        if (!v || PyDict_SetItemString(d, rg_eval_stats_name(i), v) < 0)
            Py_CLEAR(d);
        Py_XDECREF(v);
    }
    return d;
}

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

/* ladder() -> [(name, config, gym_id, summary)]: the task ladder (rg_ladder_rung), easiest first. */
static PyObject *mod_ladder(PyObject *mod, PyObject *noargs)
{
    (void)mod;
    (void)noargs;
    PyObject *list = PyList_New(0);
    const rg_rung *r;
    for (int i = 0; list && (r = rg_ladder_rung(i)); i++) {
        PyObject *t = Py_BuildValue("(ssss)", r->name, r->config, r->gym_id, r->summary);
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
    {"ladder", mod_ladder, METH_NOARGS, "ladder() -> [(name, config, gym_id, summary)], easiest first"},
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
