import { describe, expect, it } from 'vitest';
import { plannerChoiceOf, systemDefaults, withPlannerChoice } from '../../web/scene-doc/planner-choice';
import { DEFAULT_SCENE, type SceneDoc } from '../../web/share/scene-doc';

describe('the scene document planner choice', () => {
  it("reads an absent choice as Stride's walk and writes only what differs from the system's defaults", () => {
    expect(plannerChoiceOf(DEFAULT_SCENE)).toEqual(systemDefaults('stride'));
    expect(withPlannerChoice(DEFAULT_SCENE, systemDefaults('stride'))).toEqual(DEFAULT_SCENE);
    const paper = withPlannerChoice(DEFAULT_SCENE, systemDefaults('paper'));
    expect(paper.planner).toEqual({ system: 'paper' });
    expect(plannerChoiceOf(paper)).toEqual({ system: 'paper', navigation_field: false, lookahead: false, progress_choice: false, chooser: 'policy' });
    const helped = withPlannerChoice(paper, { ...systemDefaults('paper'), lookahead: true, chooser: 'random' });
    expect(helped.planner).toEqual({ system: 'paper', lookahead: true, chooser: 'random' });
    const noField = withPlannerChoice(DEFAULT_SCENE, { ...systemDefaults('stride'), navigation_field: false });
    expect(noField.planner).toEqual({ navigation_field: false });
    expect(DEFAULT_SCENE.planner).toBeUndefined(); // not edited in place
  });

  it('keeps the other planner settings', () => {
    const doc: SceneDoc = { ...DEFAULT_SCENE, planner: { sensing_range: 8, chooser: 'greedy' } };
    expect(plannerChoiceOf(doc).chooser).toBe('greedy');
    expect(withPlannerChoice(doc, systemDefaults('stride')).planner).toEqual({ sensing_range: 8 });
    expect(withPlannerChoice(doc, systemDefaults('paper')).planner).toEqual({ sensing_range: 8, system: 'paper' });
  });
});
