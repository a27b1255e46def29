// Floquet Lab: boots the worker pool, reads the state from the link, mounts the views and
// the tabs that switch between them.
import { el, message } from './dom.js';
import { WorkerPool } from './pool.js';
import { mountProgress } from './progress.js';
import { Store, VIEWS, computedHere, entryIsOurs, provenance } from './state.js';
import { describeExports } from './export.js';
import { clearRefusals } from './fields.js';
import { mountModel } from './views/model.js';
import { mountResult } from './views/result.js';
import { mountPaper } from './views/paper.js';
import { mountCompare } from './views/compare.js';
import { mountSweep } from './views/sweep.js';
import { mountLearn } from './views/learn.js';
import { mountHub } from './views/hub.js';
import { lessonCallout, mountStart } from './views/start.js';
import { LESSONS } from './lessons.js';
import { PROJECTOR, setProjector } from './display.js';
import { markReady } from './perf.js';
import { keepOffline } from './offline.js';

// The projector setting applies before anything is drawn.
document.documentElement.classList.toggle('projector', PROJECTOR);
const projector = document.getElementById('projector');
projector.setAttribute('aria-pressed', String(PROJECTOR));
projector.addEventListener('click', () => setProjector(!PROJECTOR));

const TITLES = { start: 'Start', model: 'Model and method', result: 'Result', paper: 'Paper', compare: 'Compare', sweep: 'Sweep', hub: 'Ground resonance', learn: 'Learn' };
const MOUNT = { start: mountStart, model: mountModel, result: mountResult, paper: mountPaper, compare: mountCompare, sweep: mountSweep, hub: mountHub, learn: mountLearn };

const statusLine = document.getElementById('app-status');
const notices = document.getElementById('notices');

function notice(text, kind = 'warn') {
  const close = el('button', { type: 'button', class: 'small secondary', text: 'Dismiss', 'aria-label': 'Dismiss this message' });
  const item = el('div', { class: `notice ${kind}`, role: kind === 'warn' ? 'alert' : 'status' }, el('span', { text }), close);
  close.addEventListener('click', () => item.remove());
  notices.append(item);
  return item;
}

/** Show the share link and copy it to the clipboard, or say where to copy it from. */
async function copyLink(store) {
  const link = store.link();
  const field = document.getElementById('share-link');
  field.value = link;
  field.hidden = false;
  try {
    await navigator.clipboard.writeText(link);
    statusLine.textContent = 'Link copied: opening it reproduces these numbers.';
  } catch {
    field.select();
    statusLine.textContent = 'The link is shown above the tabs: copy it from there (the browser refused clipboard access).';
  }
}

/** One tab and one empty panel per view; returns the tabs by view. */
function buildTabs(tablist, panels, select) {
  const tabs = new Map();
  for (const v of VIEWS) {
    const tab = el('button', { type: 'button', role: 'tab', id: `tab-${v}`, 'aria-controls': `view-${v}`, 'aria-selected': 'false', tabindex: '-1', text: TITLES[v] });
    tab.addEventListener('click', () => select(v));
    tablist.append(tab);
    tabs.set(v, tab);
    const panel = el('section', { role: 'tabpanel', id: `view-${v}`, 'aria-labelledby': `tab-${v}`, class: 'view', hidden: true, tabindex: '0' });
    panels.append(panel);
  }
  return tabs;
}

/** Arrow keys move between tabs (WAI-ARIA tabs pattern); Home/End go to the ends. */
function tabKeys(tablist, tabs, store, select) {
  tablist.addEventListener('keydown', (e) => {
    const i = VIEWS.indexOf(store.state.view);
    const next = { ArrowRight: i + 1, ArrowLeft: i - 1, Home: 0, End: VIEWS.length - 1 }[e.key];
    if (next === undefined) return;
    e.preventDefault();
    const v = VIEWS[(next + VIEWS.length) % VIEWS.length];
    select(v);
    tabs.get(v).focus();
  });
}

/** The lesson being followed says what to notice at the top of its own view. */
function showLesson(ctx) {
  document.getElementById('lesson-callout')?.remove();
  const n = ctx.store.state.lesson;
  const view = ctx.store.state.view;
  if (n > 0 && LESSONS[n - 1].view === view) document.querySelector(`#view-${view} .view-head`).after(lessonCallout(ctx, n));
}

/** The version line under the page and the enabled Copy link button. */
function showReady(info, pool, ctx) {
  document.getElementById('version').textContent =
    `floquet-lab ${info.version} (WebAssembly), ${pool.size} worker${pool.size === 1 ? '' : 's'} (navigator.hardwareConcurrency = ${navigator.hardwareConcurrency ?? 'unknown'})`;
  document.getElementById('copy-link').addEventListener('click', () => ctx.copyLink());
  document.getElementById('copy-link').disabled = false;
  statusLine.textContent = 'Ready.';
}

/**
 * The address bar is the state: a pasted link, Back and Forward apply their fragment as if
 * the page had been opened with it (a view rerun when more than the view changed).
 */
function followAddress(store, select) {
  const follow = () => {
    if (store.inStep()) return;
    // Back and Forward return to entries the page made; a pasted or typed link is new.
    const pasted = !entryIsOurs();
    const computed = computedHere();
    clearRefusals(document.getElementById('views'));
    const { messages } = store.load(location.hash);
    for (const m of messages) notice(m);
    select(store.state.view, { fromLink: true, reload: true, pasted, computed });
  };
  window.addEventListener('popstate', follow);
  // A shown share link follows the state, so it never offers an older one.
  store.subscribe(() => {
    const field = document.getElementById('share-link');
    if (!field.hidden) field.value = store.link();
  });
  window.addEventListener('hashchange', follow);
}

function boot(info, pool) {
  const cat = info.catalogue;
  const store = new Store(cat);
  describeExports(() => provenance(store, info.version));
  const tablist = document.getElementById('tabs');
  const panels = document.getElementById('views');
  const views = new Map();
  const ctx = {
    store, cat, pool, capabilities: info.capabilities, paper: info.paper, notice,
    show: (view, opts) => select(view, opts),
    copyLink: () => copyLink(store),
  };
  const tabs = buildTabs(tablist, panels, select);
  tabKeys(tablist, tabs, store, select);
  for (const v of VIEWS) views.set(v, MOUNT[v](document.getElementById(`view-${v}`), ctx));
  // A button that opens another view (Compute, an example) hides itself: focus goes to the
  // new view's heading instead of falling back to <body>.
  for (const h of panels.querySelectorAll('.view-head h2')) h.tabIndex = -1;

  function select(view, opts = {}) {
    if (store.state.view !== view) store.set({ view }, { push: !opts.replace, replace: opts.replace === true });
    store.seal();
    for (const [v, tab] of tabs) {
      const on = v === view;
      tab.setAttribute('aria-selected', String(on));
      tab.tabIndex = on ? 0 : -1;
      document.getElementById(`view-${v}`).hidden = !on;
    }
    document.title = `${TITLES[view]} · Floquet Lab`;
    showLesson(ctx);
    if (opts.focus) document.querySelector(`#view-${view} .view-head h2`)?.focus();
    views.get(view).activate(opts);
  }

  store.subscribe((s, changes) => { if ('lesson' in changes || 'lst' in changes) showLesson(ctx); });
  for (const m of store.messages) notice(m);
  showReady(info, pool, ctx);
  // A shared link shows its view with its numbers computed; the bare address opens Start.
  select(store.fromLink ? store.state.view : 'start', { fromLink: store.fromLink, replace: true });
  followAddress(store, select);
  document.body.dataset.ready = 'true';
  markReady();
  keepOffline();
}

mountProgress(document.getElementById('jobs'));
const pool = new WorkerPool(navigator.hardwareConcurrency, (info) => {
  try {
    boot(info, pool);
  } catch (e) {
    statusLine.textContent = 'Failed to start.';
    notice(`The page failed to start: ${message(e)}`);
    throw e;
  }
}, (error) => {
  statusLine.textContent = 'Unavailable.';
  notice(error);
}, (text) => notice(text));
