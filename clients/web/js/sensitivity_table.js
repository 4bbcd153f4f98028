// The lap-time value of each vehicle parameter (the LTO result's "sensitivities", docs/lto.md):
// one row per parameter as the result sorts them, largest effect of 1% first.

function cell(text, className) {
  const td = document.createElement('td');
  td.textContent = text;
  if (className) td.className = className;
  return td;
}

function seconds(v, digits) {
  return typeof v === 'number' ? v.toExponential(digits) : '–';
}

// Fills `table` (its tbody) from `sensitivities`; returns false when there are none to show.
export function renderSensitivityTable(table, sensitivities) {
  const body = table.tBodies[0];
  body.replaceChildren();
  if (!sensitivities || !Array.isArray(sensitivities.parameters)) return false;
  for (const p of sensitivities.parameters) {
    const tr = document.createElement('tr');
    tr.dataset.key = p.key;
    tr.append(
      cell(p.key),
      cell(typeof p.value === 'number' ? String(p.value) : '–', 'num'),
      cell(p.unit),
      cell(seconds(p.s_per_percent, 2), 'num'),
      cell(seconds(p.s_per_unit, 3), 'num'),
    );
    body.append(tr);
  }
  return body.rows.length > 0;
}
