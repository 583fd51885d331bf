/**
 * What the page says about the walks as they go: the status line, the metrics panel (from the
 * core's report of each walk, read every few frames) and the crowd's outcomes in words.
 */
import type { SimSession } from '../sim/session';
import { byId, setText } from './dom';
import type { Metrics, MetricsPanel } from './metrics-panel';
import { setStatus } from './status';

/** The metrics are read from the core once in this many frames. */
const METRICS_EVERY_FRAMES = 10;

/** The status words of one walk's outcome at time `t` (s, one decimal). */
function outcomeText(outcome: string, t: string): string | undefined {
  if (outcome === 'reached') return `reached the goal in ${t} s`;
  if (outcome === 'collision') return `collision at ${t} s`;
  if (outcome === 'stuck') return `stuck at ${t} s (no progress towards the goal)`;
  if (outcome === 'timeout') return `timed out at ${t} s`;
  return undefined;
}

/** The status line: agent 0's walk (each planner's in compare mode) and the clock. */
export function walkStatus(session: SimSession, compare: SimSession | undefined, clock: { readonly paused: boolean; readonly timeScale: number }): string {
  const words = (s: SimSession): string | undefined => outcomeText(s.outcome, (s.endedAt ?? s.time).toFixed(1));
  const t = session.time.toFixed(1);
  const running = clock.paused ? `paused at ${t} s` : `running: ${t} s at ${clock.timeScale}×`;
  if (!compare) return words(session) ?? running;
  // Compare mode: each planner's outcome in turn, named.
  const part = (s: SimSession): string => `${s.plannerName} ${words(s) ?? (clock.paused ? 'paused' : 'walking')}`;
  return `${part(session)} · ${part(compare)} (${running})`;
}

/** The crowd's outcomes in words: `crowd of 12: 7 walking, 4 reached, 1 collision`. */
export function crowdSummary(session: SimSession): string {
  const sim = session.simulation;
  if (!sim) return '';
  const counts = new Map<string, number>();
  for (let i = 1; i < sim.agentCount; i++) {
    const o = sim.outcome(i);
    const word = o === 'running' ? 'walking' : o;
    counts.set(word, (counts.get(word) ?? 0) + 1);
  }
  // A fixed order, not the map's insertion order, so the line does not reshuffle.
  const parts = ['walking', 'reached', 'collision', 'stuck', 'timeout'].filter((w) => counts.has(w)).map((w) => `${counts.get(w)} ${w}`);
  return `crowd of ${sim.agentCount - 1}: ${parts.join(', ')}`;
}

/** Agent 0's outcome and time in a walk (the core's: its end, or now while it walks). */
export function timeOf(session: SimSession): Metrics {
  return { outcome: session.outcome, time_s: session.endedAt ?? session.time };
}

/** Agent 0's metrics in a walk, from the core's report. */
export function metricsOf(session: SimSession): Metrics {
  const sim = session.simulation;
  const { outcome, time_s } = timeOf(session);
  if (!sim) return { outcome, time_s };
  const r = sim.report(0) as {
    path_length_m?: number;
    transitions?: number;
    foot_skate_mm_per_frame?: number;
  } | null;
  return {
    outcome,
    time_s,
    distance_m: r?.path_length_m,
    path_length_ratio: session.pathLengthRatio(r?.path_length_m),
    transitions: r?.transitions,
    foot_skate_mm_per_frame: r?.foot_skate_mm_per_frame,
  };
}

/** The readouts of each frame: the status line every frame, the metrics and the crowd's line every few. */
export class WalkReadouts {
  #frame = 0;

  constructor(readonly metrics: MetricsPanel) {}

  /** The metrics columns: one per walk shown (fuzzy+RL and pure-RL in compare mode); read again next frame. */
  setWalks(session: SimSession, compare: SimSession | undefined): void {
    this.metrics.setColumns(compare ? [session.plannerName, compare.plannerName] : [session.plannerName]);
    this.#frame = 0;
  }

  /** After a frame: `crowd` is how many agents besides agent 0 are shown. */
  update(session: SimSession, compare: SimSession | undefined, clock: { readonly paused: boolean; readonly timeScale: number }, crowd: number): void {
    setStatus(walkStatus(session, compare, clock));
    if (this.#frame++ % METRICS_EVERY_FRAMES !== 0) {
      // The outcome and the time every frame, from the same numbers as the status line.
      this.metrics.updateSome(timeOf(session), 0);
      if (compare) this.metrics.updateSome(timeOf(compare), 1);
      return;
    }
    this.metrics.update(metricsOf(session), 0);
    if (compare) this.metrics.update(metricsOf(compare), 1);
    setText(byId('crowd-status'), crowd > 0 ? crowdSummary(session) : '');
  }
}
