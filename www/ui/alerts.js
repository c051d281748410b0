// The visible message region. Errors are always shown here (not only in the console).

import { h, clear } from './dom.js';

export function createAlerts(region) {
  function show({ kind = 'error', title, message, details, id }) {
    if (id) region.querySelector(`[data-alert-id="${CSS.escape(id)}"]`)?.remove();
    const item = h('div', {
      class: ['alert', `alert-${kind}`],
      dataset: id ? { alertId: id } : undefined,
      attrs: { role: kind === 'error' ? 'alert' : 'status' },
    },
    h('div', { class: 'alert-body' },
      title ? h('p', { class: 'alert-title', text: title }) : null,
      message ? h('p', { class: 'alert-message', text: message }) : null,
      details ? h('p', { class: 'alert-details', text: details }) : null),
    h('button', {
      type: 'button', class: 'alert-close', text: '\u00d7',
      attrs: { 'aria-label': 'Dismiss this message' },
      on: { click: () => { item.remove(); region.hidden = !region.childElementCount; } },
    }));
    region.append(item);
    region.hidden = false;
    return item;
  }
  function clearAll(kind) {
    if (!kind) clear(region);
    else region.querySelectorAll(`.alert-${kind}`).forEach((el) => el.remove());
    region.hidden = !region.childElementCount;
  }
  return { show, clear: clearAll };
}
