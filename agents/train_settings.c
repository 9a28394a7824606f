/* Training settings from the public rg_train_opts and "KEY=VALUE" hyperparameters to the full
 * settings of the option tables (train_options.h), and their help. */
#include <stdio.h>
#include <string.h>

#include "rocketgym/error.h"
#include "trainer_internal.h"

void rg_train_conf_defaults(rg_train_conf *o, int agent, const rg_model *m)
{
    const rg_agent_ops *a = rg_agent_of(agent);
    memset(o, 0, sizeof *o);
    o->agent = agent;
    rg_options_defaults(rg_common_options, rg_n_common_options, o);
    if (!a)
        return;
    rg_options_defaults(a->options, a->noptions, o);
    if (a->defaults)
        a->defaults(o, m);
}

void rg_train_defaults(rg_train_opts *opts, int agent)
{
    rg_train_conf c;
    memset(&c, 0, sizeof c);
    rg_options_defaults(rg_common_options, rg_n_common_options, &c);
    memset(opts, 0, sizeof *opts);
    opts->size = sizeof *opts;
    opts->agent = agent;
    opts->episodes = c.episodes;
    opts->threads = c.threads;
    opts->eval_every = c.eval_every;
    opts->eval_episodes = c.eval_episodes;
}

int rg_train_conf_set(rg_train_conf *o, const char *key, const char *text, char *err, size_t errlen)
{
    const rg_agent_ops *a = rg_agent_of(o->agent);
    rg_jctx ctx = {"--set", err, errlen};
    const rg_option *opt = a ? rg_option_find(a->options, a->noptions, key) : NULL;
    if (!opt || !(opt->flags & RG_OPT_SET)) {
        char names[256] = "";
        for (size_t k = 0; a && k < a->noptions; k++)
            if (a->options[k].flags & RG_OPT_SET)
                snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s", *names ? ", " : "",
                         a->options[k].name);
        return rg_jfail(&ctx, RG_EINVAL, NULL, "unknown hyperparameter '%s' (the %s agent has %s)", key,
                        a ? a->name : "unknown", names);
    }
    return rg_option_parse(opt, o, text, &ctx, NULL);
}

/* Applies one "KEY=VALUE" of rg_train_opts.set to o. */
static int set_pair(rg_train_conf *o, const char *kv, char *err, size_t errlen)
{
    const char *eq = kv ? strchr(kv, '=') : NULL;
    char key[32];
    if (!eq || eq == kv || (size_t)(eq - kv) >= sizeof key) {
        if (err && errlen)
            snprintf(err, errlen, "--set: '%s' is not KEY=VALUE", kv ? kv : "(null)");
        return RG_EINVAL;
    }
    memcpy(key, kv, (size_t)(eq - kv));
    key[eq - kv] = '\0';
    return rg_train_conf_set(o, key, eq + 1, err, errlen);
}

size_t rg_train_help(char *buf, size_t len)
{
    size_t at = 0;
    if (len)
        buf[0] = '\0';
    for (int k = 0; k < rg_n_agents; k++) {
        int n = snprintf(at < len ? buf + at : NULL, at < len ? len - at : 0, "    %s agent:\n", rg_agents[k]->name);
        at += n > 0 ? (size_t)n : 0;
        rg_options_help(rg_agents[k]->options, rg_agents[k]->noptions, buf, len, &at);
    }
    return at;
}

static int fail(char *err, size_t errlen, const char *msg)
{
    if (err && errlen)
        snprintf(err, errlen, "%s", msg);
    return RG_EINVAL;
}

int rg_train_create(const rg_model *m, const rg_train_opts *opts, rg_trainer **out, char *err, size_t errlen)
{
    if (out)
        *out = NULL;
    if (!m || !opts || !out)
        return fail(err, errlen, "rg_train_create: no model, settings or output given");
    if (opts->size != sizeof *opts) {
        char msg[128];
        snprintf(msg, sizeof msg, "rg_train_opts.size is %zu, this library's is %zu (fill it with rg_train_defaults)",
                 opts->size, sizeof *opts);
        return fail(err, errlen, msg);
    }
    if (opts->nset < 0 || (opts->nset > 0 && !opts->set))
        return fail(err, errlen, "rg_train_opts.set: nset must be 0 or count the entries of set");
    rg_train_conf c;
    rg_train_conf_defaults(&c, opts->agent, m);
    c.episodes = opts->episodes;
    c.seed = opts->seed;
    c.threads = opts->threads;
    c.eval_every = opts->eval_every;
    c.eval_episodes = opts->eval_episodes;
    for (int k = 0; k < opts->nset; k++) {
        int rc = set_pair(&c, opts->set[k], err, errlen);
        if (rc)
            return rc;
    }
    return rg_train_create_conf(m, &c, out, err, errlen);
}
