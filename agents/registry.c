/* The agents train can run: one line each. The position is the agent's id (rg_train_opts.agent,
 * RG_AGENT_* in rocketgym/agents.h). */
#include <string.h>

#include "agent.h"

const rg_agent_ops *const rg_agents[] = {
    &rg_agent_linear,  // RG_AGENT_LINEAR
    &rg_agent_tabular, // RG_AGENT_TABULAR
};
const int rg_n_agents = (int)(sizeof rg_agents / sizeof rg_agents[0]);

const rg_agent_ops *rg_agent_of(int id) { return id >= 0 && id < rg_n_agents ? rg_agents[id] : NULL; }

int rg_train_agent(const char *name)
{
    for (int k = 0; name && k < rg_n_agents; k++)
        if (strcmp(rg_agents[k]->name, name) == 0)
            return k;
    return -1;
}

const char *rg_train_agent_name(int agent)
{
    const rg_agent_ops *a = rg_agent_of(agent);
    return a ? a->name : NULL;
}
