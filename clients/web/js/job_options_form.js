// The job options as form fields: filled with the API's defaults (GET /v1/job-options), read
// back into the "options" object of POST /v1/jobs, and the API's validation error placed at the
// field it names (problem "field": "options.nodes"). The API stays the one judge of what is
// valid: the fields carry no min/max of their own that could disagree with it.

function fields(fieldset) {
  return [...fieldset.querySelectorAll('[data-option]')];
}

function defaultText(value) {
  if (value === null || value === undefined) return 'none';
  if (typeof value === 'boolean') return value ? 'on' : 'off';
  return String(value);
}

// defaults: the "lto" or "sim" object of GET /v1/job-options.
export function fillDefaults(fieldset, defaults) {
  for (const input of fields(fieldset)) {
    const key = input.dataset.option;
    if (!(key in defaults)) continue;
    const value = defaults[key];
    if (input.type === 'checkbox') input.checked = Boolean(value);
    else input.value = value === null ? '' : String(value);
    input.closest('.field').title = `API default: ${defaultText(value)}`;
    input.dataset.default = defaultText(value);
  }
}

// Empty fields are left out, so the API fills in its default; a number field holding text
// that is not a number is sent as typed, for the API to name.
export function readOptions(fieldset) {
  const options = {};
  for (const input of fields(fieldset)) {
    const key = input.dataset.option;
    if (input.type === 'checkbox') {
      options[key] = input.checked;
    } else if (input.value !== '') {
      const numeric = input.type === 'number' || input.dataset.numeric === 'true';
      options[key] = numeric && Number.isFinite(Number(input.value)) ? Number(input.value)
        : input.value;
    }
  }
  return options;
}

// Editing a field the API complained about takes its complaint away.
export function clearErrorsOnEdit(fieldset) {
  const clear = (ev) => {
    const field = ev.target.closest('.field');
    if (!field) return;
    field.classList.remove('invalid');
    field.querySelector('.field-error').textContent = '';
  };
  fieldset.addEventListener('input', clear);
  fieldset.addEventListener('change', clear);
}

export function clearFieldErrors(fieldset) {
  for (const field of fieldset.querySelectorAll('.field')) {
    field.classList.remove('invalid');
    field.querySelector('.field-error').textContent = '';
  }
}

// A number field holding text that is not a number reads as empty (the browser's badInput), which
// would silently send the API's default: say so at the field instead. True when any was found.
export function placeUnreadableNumbers(fieldset) {
  let found = false;
  for (const input of fields(fieldset)) {
    if (!input.validity || !input.validity.badInput) continue;
    const field = input.closest('.field');
    field.classList.add('invalid');
    field.querySelector('.field-error').textContent =
      'not a number: enter a number, or leave the field empty for the API default';
    if (!found) {
      fieldset.closest('details').open = true;
      input.focus();
    }
    found = true;
  }
  return found;
}

// Puts the problem's detail under the field it names; false when it names none of these.
export function placeFieldError(fieldset, problem) {
  const match = /^options\.(\w+)$/.exec(problem && problem.field ? problem.field : '');
  if (!match) return false;
  const input = fieldset.querySelector(`[data-option="${match[1]}"]`);
  if (!input) return false;
  const field = input.closest('.field');
  field.classList.add('invalid');
  field.querySelector('.field-error').textContent = problem.detail || problem.title;
  fieldset.closest('details').open = true;
  input.focus();
  return true;
}
