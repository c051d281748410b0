// The view (tab) bar. Each view is a module with `create(panel, ctx)` returning a controller
// { update(result), clear(), refresh(), visible?(on) }; `visible(true)` is called when its tab is
// selected and `visible(false)` when another is (views that compute in the worker compute only
// while visible: ui/compute.js). Log, Spectra, Planner, Identification, Filter and Teaching.

import { h } from '../ui/dom.js';
import { createLogView } from './log.js';
import { createSpectraView } from './spectra.js';
import { createPlannerView } from './planner.js';
import { createIdentifyView } from './identify.js'; // Identification (issue 4)
import { createFilterView } from './filter.js'; // Kalman: Filter and Teaching views
import { createTeachingView } from './teaching.js';
import { createCompareView } from './compare.js'; // issue 13: several logs side by side

export const VIEWS = [
  { id: 'log', label: 'Log', create: createLogView },
  { id: 'spectra', label: 'Spectra', create: createSpectraView },
  { id: 'planner', label: 'Planner', create: createPlannerView },
  { id: 'identify', label: 'Identification', create: createIdentifyView },
  // Kalman (issue 5): the filter on the log, and the paper's simulation for teaching.
  { id: 'filter', label: 'Filter', create: createFilterView },
  { id: 'teaching', label: 'Teaching', create: createTeachingView },
  // Several logs (issue 13): its tab is hidden until more than one log is loaded (available()).
  { id: 'compare', label: 'Compare', create: createCompareView, hidden: true },
];

export function mountViews(tablist, panels, ctx) {
  const controllers = new Map();
  const allTabs = [];
  for (const view of VIEWS) {
    const tabId = `tab-${view.id}`, panelId = `view-${view.id}`;
    const live = typeof view.create === 'function';
    const tab = h('button', {
      type: 'button', id: tabId, class: 'tab',
      attrs: {
        role: 'tab', 'aria-controls': live ? panelId : null,
        'aria-selected': 'false', 'aria-disabled': live ? null : 'true', tabindex: '-1',
        title: live ? null : `${view.soon} \u2014 coming in a later version`,
      },
    }, view.label, live ? null : h('span', { class: 'tab-soon', text: 'soon' }));
    tab.hidden = Boolean(view.hidden);
    tab.addEventListener('click', () => { if (live && current !== view.id) select(view.id); });
    allTabs.push(tab);
    tablist.append(tab);
    if (live) {
      const panel = h('section', { id: panelId, class: 'view', attrs: { role: 'tabpanel', 'aria-labelledby': tabId, tabindex: '-1' }, hidden: true });
      panels.append(panel);
      controllers.set(view.id, { tab, panel, ctl: view.create(panel, ctx) });
    }
  }

  // WAI-ARIA tabs: one tab in the Tab sequence (roving tabindex), arrow keys, Home and End move
  // between tabs, and Tab goes on into the selected tab's panel (which follows the file form in
  // the page, so the browser's own order would not).
  tablist.addEventListener('keydown', (e) => {
    const tabs = allTabs.filter((t) => !t.hidden);
    const i = tabs.indexOf(document.activeElement);
    if (i < 0) return;
    if (e.key === 'Tab' && !e.shiftKey && !e.altKey && !e.ctrlKey && !e.metaKey) {
      e.preventDefault();
      focusPanel();
      return;
    }
    let j = null;
    if (e.key === 'ArrowRight') j = (i + 1) % tabs.length;
    else if (e.key === 'ArrowLeft') j = (i - 1 + tabs.length) % tabs.length;
    else if (e.key === 'Home') j = 0;
    else if (e.key === 'End') j = tabs.length - 1;
    if (j == null) return;
    e.preventDefault();
    tabs.forEach((t, k) => t.setAttribute('tabindex', k === j ? '0' : '-1'));
    tabs[j].focus();
  });

  let current = null;
  /** Focus the selected view's panel (programmatically focusable: tabindex −1). */
  function focusPanel() { controllers.get(current)?.panel.focus(); }
  function select(id) {
    const previous = current;
    current = id;
    for (const [vid, { tab, panel }] of controllers) {
      const on = vid === id;
      tab.setAttribute('aria-selected', String(on));
      panel.hidden = !on;
    }
    allTabs.forEach((t) => t.setAttribute('tabindex', t.getAttribute('aria-selected') === 'true' ? '0' : '-1'));
    if (previous && previous !== id) controllers.get(previous)?.ctl.visible?.(false);
    controllers.get(id)?.ctl.refresh?.();
    controllers.get(id)?.ctl.visible?.(true);
  }
  select(VIEWS[0].id);

  const each = (fn) => { for (const { ctl } of controllers.values()) fn(ctl); };
  return {
    update: (result) => each((c) => c.update(result)),
    clear: () => each((c) => c.clear()),
    refresh: () => each((c) => c.refresh?.()),
    get current() { return current; },
    /** A view's controller (e.g. the Compare view's show()). */
    view: (id) => controllers.get(id)?.ctl,
    /** Shows or hides a view's tab; hiding the current view selects the first. */
    available(id, on) {
      const c = controllers.get(id);
      if (!c) return;
      c.tab.hidden = !on;
      if (!on && current === id) select(VIEWS[0].id);
    },
    focusPanel,
  };
}
