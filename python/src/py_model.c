/* rocketgym._core.Model: a parsed config (rg_model), and model_load and model_parse. */
#include "core.h"

#include <string.h>

typedef struct {
    PyObject_HEAD rg_model *m; // owned
} ModelObject;

static void Model_dealloc(ModelObject *self)
{
    rg_model_free(self->m);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

PyObject *model_wrap(rg_model *m)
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
PyObject *mod_model_load(PyObject *mod, PyObject *arg)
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
PyObject *mod_model_parse(PyObject *mod, PyObject *args)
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

PyTypeObject ModelType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "rocketgym._core.Model",
    .tp_basicsize = sizeof(ModelObject),
    .tp_dealloc = (destructor)Model_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "A parsed config (rg_model); made by model_load or model_parse.",
    .tp_methods = Model_methods,
};

const rg_model *model_of(PyObject *o)
{
    if (!PyObject_TypeCheck(o, &ModelType)) {
        PyErr_SetString(PyExc_TypeError, "expected a rocketgym._core.Model");
        return NULL;
    }
    return ((ModelObject *)o)->m;
}
