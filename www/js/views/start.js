// Start: what the tool does in one line, and guided lessons as the first choice. A lesson
// sets its case, opens its view, computes it and says there what to notice (the callout at
// the top of that view, with the next lesson).
import { el } from '../dom.js';
import { LESSONS } from '../lessons.js';
import { defaults } from '../state.js';

/**
 * Open a case (a lesson's or a Learn example's): every field at its default but the view,
 * then the case's own, so that its link and numbers are the same whatever was open before
 * (a sweep's range, a map run or Compare's figures left earlier would otherwise stay in it).
 * `lesson` is the lesson's number (from 1), 0 for an example; `step` the step of a lesson with steps.
 */
export function openCase(ctx, { state, view, run }, lesson = 0, step = 0) {
  const s = ctx.store.state;
  const target = { ...defaults(ctx.store.fields), ...state, lesson, lst: step };
  delete target.view;
  // Only the fields that change: a view listening for some (the time response's) is not
  // told of fields that stay as they were.
  const changes = Object.fromEntries(Object.entries(target).filter(([k, v]) => String(v) !== String(s[k])));
  ctx.store.set(changes);
  ctx.show(view, { force: true, run: run === true, focus: true });
}

// A lesson of the Ground resonance view names a hub preset instead.
const available = (ctx, l) => (l.state.hp ? (ctx.cat.hub_presets ?? []).some((p) => p.name === l.state.hp) : ctx.cat.presets.some((p) => p.name === l.state.preset));

/** Step `k` of a lesson with steps: its heading, what to notice and the button to the next step (null after the last). */
function lessonStep(ctx, l, n, k) {
  const step = l.steps[Math.min(k, l.steps.length - 1)];
  const next = l.steps[k + 1];
  return {
    heading: `, step ${k + 1} of ${l.steps.length}: ${step.title}`, notice: step.notice,
    button: next ? el('button', { type: 'button', id: 'lesson-step-next', text: `Next step: ${next.title}`, onclick: () => openCase(ctx, { state: next.state, view: l.view, run: l.run }, n, k + 1) }) : null,
  };
}

/** The callout of lesson `n` (from 1) at the top of its view: what to notice, and what next. */
export function lessonCallout(ctx, n) {
  const l = LESSONS[n - 1];
  const next = LESSONS.slice(n).find((x) => available(ctx, x));
  const k = LESSONS.indexOf(next) + 1;
  const step = l.steps ? lessonStep(ctx, l, n, ctx.store.state.lst) : { heading: '', notice: l.notice, button: null };
  return el('aside', { class: 'lesson-callout', id: 'lesson-callout', 'aria-labelledby': 'lesson-callout-h' },
    el('h3', { id: 'lesson-callout-h', text: `Lesson ${n} of ${LESSONS.length}: ${l.title}${step.heading}` }),
    el('p', { text: `What to notice: ${step.notice}` }),
    el('div', { class: 'actions' }, step.button,
      next && !step.button ? el('button', { type: 'button', id: 'lesson-next', text: `Next: ${next.title}`, onclick: () => openCase(ctx, next, k) }) : null,
      el('button', { type: 'button', class: 'secondary', id: 'lesson-all', text: 'All lessons', onclick: () => ctx.show('start', { focus: true }) }),
      el('button', { type: 'button', class: 'secondary', id: 'lesson-end', text: 'End the lesson', onclick: () => ctx.store.set({ lesson: 0 }) })));
}

export function mountStart(section, ctx) {
  const list = el('ol', { class: 'lessons' });
  LESSONS.forEach((l, i) => {
    if (!available(ctx, l)) return;
    list.append(el('li', {}, el('button', { type: 'button', class: 'lesson', id: `lesson-${l.id}`, onclick: () => openCase(ctx, l, i + 1) },
      el('strong', { text: `${i + 1}. ${l.title}` }), el('span', { text: l.blurb }))));
  });
  section.append(
    el('div', { class: 'view-head' }, el('h2', { text: 'Start here' })),
    el('p', { class: 'start-line', text: 'Floquet Lab tells whether a helicopter rotor’s flapping and lagging blades are stable, from the Floquet multipliers of their periodic equations, computed in your browser.' }),
    el('h3', { text: 'Lessons: each sets a case, computes it and says what to notice' }),
    list,
    el('p', { class: 'note', text: 'Or set up your own rotor in Model and method, then Compute; Learn explains the theory; every state is a link (Copy link).' }));
  return { activate() {} };
}
