/** Which planner walks agent 0: the paper's fuzzy+RL, the pure-RL baseline, or both at once. */
export type PlannerMode = 'fuzzy' | 'pure-rl' | 'compare';
