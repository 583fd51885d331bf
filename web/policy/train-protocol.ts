/** Messages between the page and the training worker. */
import type { CurvePoint } from '../bridge/policy';

export interface TrainRequest {
  type: 'train';
  dbJson: string;
  seed: number;
  /** 0: the core's default. */
  episodes: number;
  algorithm: 'q' | 'sarsa';
}

export type TrainMessage =
  | { type: 'progress'; fraction: number; episodesDone: number; episodesTotal: number; curve: CurvePoint[] }
  | { type: 'done'; policyJson: string; curveCsv: string; curve: CurvePoint[]; seconds: number }
  | { type: 'error'; message: string };

/** Train the pure-RL baseline for one density (the planner worker). */
export interface PureRlTrainRequest {
  type: 'train-pure-rl';
  dbJson: string;
  density: 'sparse' | 'semi-cluttered' | 'cluttered';
  episodes: number;
  seed: number;
}

export type PureRlTrainMessage = { type: 'done'; plannerJson: string; seconds: number } | { type: 'error'; message: string };
