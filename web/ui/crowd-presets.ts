/**
 * The crowd scenarios of `stride crowd-bench` (docs/crowds.md) the preset picker lists beside
 * the paper's environments: files of public/scenes/ written by `stride crowd-bench
 * --write-scene`, each with the number of agents it holds (the scene's own and the crowd).
 * No imports: the unit tests read it in Node.
 */
export interface CrowdPreset {
  /** The file's name in public/scenes/, without `.json`; also the option's value. */
  readonly name: string;
  readonly label: string;
  readonly agents: number;
}

export const CROWD_PRESETS: readonly CrowdPreset[] = [
  { name: 'circle-24', label: 'circle swap, 24 agents', agents: 24 },
  { name: 'circle-48', label: 'circle swap, 48 agents', agents: 48 },
  { name: 'circle-24-obstacles', label: 'circle swap, 24 agents, 4 cylinders', agents: 24 },
  { name: 'crossing-40', label: 'crossing flows, 40 agents', agents: 40 },
  { name: 'bottleneck-20', label: 'bottleneck (1.5 m door), 20 agents', agents: 20 },
  { name: 'preset-sparse-50', label: 'sparse, crowd of 50', agents: 50 },
  { name: 'preset-semi-50', label: 'semi-cluttered, crowd of 50', agents: 50 },
  { name: 'preset-cluttered-50', label: 'cluttered, crowd of 50', agents: 50 },
];
