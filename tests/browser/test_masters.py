"""Every master notebook in a real JupyterLab: run all, no errors, every control really does something.

For each ``autograder/source/lecture5/*.ipynb`` (so a new chapter is covered
as soon as its master exists): open it, Run → Run All Cells, and check that
no error or stderr output appears and that every widget renders. Then, in
every cell that shows a widget, the controls are found in the DOM and used as
a student would:

* every slider is moved by keyboard (arrow keys, then End and Home on its
  handle) and by typing a value into its readout;
* every button is clicked (one that changes nothing the first time, such as
  Reset, is clicked again after the others have changed the state);
* every dropdown, toggle button, checkbox and number box is switched or retyped,
  and every animation (``Play``) is started and stopped;

and each time the figure (an ``<img>`` whose ``src`` changes) or the text of
the outputs must change, with no new error. Sliders and buttons must carry a
label, and figures must be readable at the default zoom. Screenshots of every
simulation, before and after, go to ``artifacts/browser/<notebook>/``.
"""

from __future__ import annotations

import re
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.browser

MASTERS = Path(__file__).resolve().parents[2] / "autograder" / "source" / "lecture5"
NOTEBOOKS = sorted(p.name for p in MASTERS.glob("*.ipynb"))

#: A figure is readable at the default zoom when shown at least this wide (CSS px) ...
MIN_RENDERED_WIDTH = 500
#: ... from a PNG at least this wide, not shrunk below this fraction of its natural size.
MIN_NATURAL_WIDTH = 500
MIN_SCALE = 0.7


def _label_of_slider(slider) -> str:
    return slider.evaluate("""s => {
        const l = s.querySelector('.widget-label'); const h = s.querySelector('[role=slider]');
        return ((l && l.textContent) || (h && (h.getAttribute('aria-label') || '')) || '').trim(); }""")


def _label_of_button(button) -> str:
    return button.evaluate("b => (b.textContent || b.getAttribute('aria-label') || b.title || '').trim()")


def _label_of_control(box) -> str:
    """The description of a dropdown, checkbox or text box (its label element, or an aria-label)."""
    return box.evaluate("""b => {
        const texts = Array.from(b.querySelectorAll('.widget-label, .widget-label-basic, label'))
          .map(l => l.textContent.replace(/[\\u200b\\s]+/g, ' ').trim()).filter(Boolean);
        const i = b.querySelector('input, select');
        return (texts.sort((x, y) => y.length - x.length)[0] || (i && i.getAttribute('aria-label')) || '').trim(); }""")


def _truncated(element) -> bool:
    """The text of ``element`` does not fit in it (shown with an ellipsis, or clipped)."""
    return element.evaluate("e => e.scrollWidth > e.clientWidth + 1")


class Exerciser:
    """Uses every control of one widget cell and records what did not work."""

    def __init__(self, nb, cell: int, shots: Path, name: str):
        self.nb, self.cell, self.shots, self.name = nb, cell, shots, name
        self.area = nb.output_area(cell)
        self.problems: list[str] = []
        self.log: list[str] = []  # "what: seconds until the change (or 'no change')"

    def _errors(self) -> list[str]:
        return self.nb.cells().nth(self.cell).evaluate(
            """(c) => Array.from(c.querySelectorAll('.jp-OutputArea-output')).filter(o =>
                 o.matches('[data-mime-type="application/vnd.jupyter.stderr"]') || /Traceback/.test(o.textContent))
                   .filter(o => !o.querySelector('.jp-OutputArea-output'))  // the innermost output only
               .map(o => o.textContent.trim().slice(0, 1500))""")

    def expect_change(self, what: str, act, moved=None, timeout_ms: int = 6_000, settle: bool = True) -> bool:
        """Do ``act`` and wait for the figure or the output to change; record new errors.

        ``moved``, if given, tells whether the control itself reacted; when it
        did not within a second, there is no point waiting for the figure.
        """
        errors_before = len(self._errors())
        before = self.nb.snapshot(self.cell)
        t0 = time.perf_counter()
        act()
        if moved is not None:
            deadline = time.monotonic() + 1.5
            while not moved() and time.monotonic() < deadline:
                self.nb.page.wait_for_timeout(50)
            if not moved():
                self.log.append(f"{what}: control did not move")
                return False
        changed = self.nb.wait_changed(self.cell, before, timeout_ms=timeout_ms, settle_ms=250 if settle else 0)
        self.log.append(f"{what}: {time.perf_counter() - t0:.2f} s" + ("" if changed else " (no change)"))
        errors = self._errors()[errors_before:]
        if errors:
            self.problems.append(f"{what}: an error appeared in the widget's output:\n{errors[0]}")
        return changed

    # -- sliders
    def sliders(self) -> None:
        sliders = self.area.locator(".widget-slider")
        for i in range(sliders.count()):
            slider = sliders.nth(i)
            label = _label_of_slider(slider) or f"slider #{i}"
            if not _label_of_slider(slider):
                self.problems.append(f"slider #{i} has no label (description or aria-label)")
            handle = slider.locator("[role=slider]").first
            if slider.evaluate("s => s.classList.contains('mod-disabled') || !!s.querySelector('[disabled]')"):
                continue
            self._keyboard(label, slider, handle)
            self._readout(label, slider, handle)

    def _value(self, handle):
        v = handle.evaluate("h => [h.getAttribute('aria-valuenow'), h.getAttribute('aria-valuemin'), "
                            "h.getAttribute('aria-valuemax')]")
        try:
            return tuple(float(x) for x in v)
        except (TypeError, ValueError):  # a SelectionSlider: index-free text values
            return None

    @staticmethod
    def _shown(slider, handle) -> tuple:
        """What the slider shows: its handle's aria-valuenow and its readout's text."""
        return slider.evaluate("""(s) => { const r = s.querySelector('.widget-readout');
            const h = s.querySelector('[role=slider]');
            return [h && h.getAttribute('aria-valuenow'), r && r.textContent.trim()]; }""")

    def _keyboard(self, label: str, slider, handle) -> None:
        value = self._value(handle)
        at_max = value is not None and value[0] >= value[2]
        moves = ["ArrowLeft" if at_max else "ArrowRight", "End", "Home"]
        for key in moves:
            v_before = self._shown(slider, handle)
            handle.focus()
            if key in ("End", "Home") and value is not None and v_before[0] == str(
                    handle.get_attribute("aria-valuemax" if key == "End" else "aria-valuemin")):
                continue  # already there: the key would not move it

            def act(key=key):
                handle.focus()
                self.nb.page.keyboard.press(key)

            changed = self.expect_change(f"slider '{label}' ({key})", act,
                                         moved=lambda: self._shown(slider, handle) != v_before)
            moved = self._shown(slider, handle) != v_before
            if moved and not changed:
                self.problems.append(f"slider '{label}': pressing {key} moved it "
                                     f"({v_before} → {self._shown(slider, handle)}) "
                                     "but neither the figure nor the output changed")
            elif not moved and key.startswith("Arrow"):
                self.problems.append(f"slider '{label}': pressing {key} on its handle did not move it")
        self.nb.page.wait_for_timeout(50)
        self.shoot(f"slider-{label}-keyboard")

    def _readout(self, label: str, slider, handle) -> None:
        readout = slider.locator(".widget-readout")
        if not readout.count() or readout.get_attribute("contenteditable") != "true":
            return  # no editable readout (a SelectionSlider, or readout=False)
        value = self._value(handle)
        if value is None:
            return
        now, lo, hi = value
        text = readout.text_content().strip()
        decimals = len(text.split(".", 1)[1]) if "." in text else 0
        candidates = [lo + 0.25 * (hi - lo), lo + 0.75 * (hi - lo)]
        target = max(candidates, key=lambda t: abs(t - now))
        try:
            shown = float(text)
        except ValueError:
            shown = now
        if abs(shown - now) > 1e-9 + 1e-3 * abs(now) and abs(shown - 10 ** now) <= 1e-2 * abs(10 ** now):
            typed = f"{10 ** target:.3g}"  # a FloatLogSlider: the handle moves in log10 of the readout
        else:
            typed = f"{target:.{decimals}f}"

        def act():
            readout.click()
            self.nb.page.keyboard.press("Control+a")
            self.nb.page.keyboard.type(typed)
            self.nb.page.keyboard.press("Enter")

        changed = self.expect_change(f"slider '{label}' (typed {typed})", act)
        if not changed:
            self.problems.append(f"slider '{label}': typing {typed} into its readout changed neither "
                                 f"the figure nor the output (readout now {readout.text_content().strip()!r})")
        self.shoot(f"slider-{label}-typed")

    # -- buttons and other controls
    def buttons(self) -> None:
        buttons = self.area.locator("button.widget-button:not(.widget-toggle-button)")
        labels, unchanged, changers = [], [], []
        for i in range(buttons.count()):
            button = buttons.nth(i)
            label = _label_of_button(button)
            labels.append(label)
            if not label:
                self.problems.append(f"button #{i} has no label (text, aria-label or tooltip)")
            elif _truncated(button):
                self.problems.append(f"button '{label}': its label is cut off (widen the button or shorten the text)")
            if button.is_disabled() or button.evaluate("b => !!b.closest('.widget-play')"):
                continue
            if self.expect_change(f"button '{label}'", button.click):
                changers.append(i)
            else:
                unchanged.append(i)
        for i in unchanged:  # e.g. Reset while nothing had changed yet: change the state, then retry
            label = labels[i]
            if not changers:
                self.problems.append(f"button '{label}': clicking it changed neither the figure nor the output")
                continue
            buttons.nth(changers[0]).click()
            self.nb.page.wait_for_timeout(300)
            if not self.expect_change(f"button '{label}' (again)", buttons.nth(i).click):
                self.problems.append(f"button '{label}': clicking it changed neither the figure nor the output, "
                                     f"even after '{labels[changers[0]]}' had changed the state")
        if labels:
            self.shoot("buttons")

    def others(self) -> None:
        toggles = self.area.locator(".widget-toggle-buttons")
        for i in range(toggles.count()):
            for k in range(toggles.nth(i).locator("button").count()):
                b = toggles.nth(i).locator("button").nth(k)
                if not _label_of_button(b):
                    self.problems.append(f"toggle button #{k} has no label (text, aria-label or tooltip)")
                elif _truncated(b):
                    self.problems.append(f"toggle button '{_label_of_button(b)}': its label is cut off")
            off = toggles.nth(i).locator("button.widget-toggle-button:not(.mod-active)")
            if off.count():
                label = _label_of_button(off.first)
                if not self.expect_change(f"toggle '{label}'", off.first.click):
                    self.problems.append(f"toggle button '{label}' changed neither the figure nor the output")
        selects = self.area.locator(".widget-dropdown select")
        for i in range(selects.count()):
            select = selects.nth(i)
            if not _label_of_control(self.area.locator(".widget-dropdown").nth(i)):
                self.problems.append(f"dropdown #{i} has no label (description)")
            options = select.locator("option")
            if options.count() < 2:
                continue
            current = select.input_value()
            other = next(v for v in (options.nth(k).get_attribute("value") for k in range(options.count()))
                         if v != current)
            if not self.expect_change(f"dropdown → {other}", lambda: select.select_option(other)):
                self.problems.append(f"dropdown: choosing {other!r} changed neither the figure nor the output")
        boxes = self.area.locator(".widget-checkbox")
        for i in range(boxes.count()):
            label = _label_of_control(boxes.nth(i)) or f"checkbox #{i}"
            if label.startswith("checkbox #"):
                self.problems.append(f"{label} has no label")
            if not self.expect_change(f"checkbox '{label}'", boxes.nth(i).locator("input").first.click):
                self.problems.append(f"checkbox '{label}' changed neither the figure nor the output")
        plays = self.area.locator(".widget-play")
        for i in range(plays.count()):
            # ipywidgets' Play has icon-only buttons without labels (upstream); it is driven, not label-checked
            play, stop = plays.nth(i).locator("button:has(.fa-play)"), plays.nth(i).locator("button:has(.fa-stop)")
            if not play.count() or play.first.is_disabled():
                continue
            if not self.expect_change(f"play #{i}", play.first.click, settle=False):  # it keeps changing
                self.problems.append(f"pressing play on animation #{i} changed neither the figure nor the output")
            if stop.count():
                self.expect_change(f"stop #{i}", stop.first.click, timeout_ms=1_500)
            self.shoot(f"play-{i}")
        numbers = self.area.locator(".widget-text:has(input[type=number])")
        for i in range(numbers.count()):
            box = numbers.nth(i)
            label = _label_of_control(box) or f"number box #{i}"
            if label.startswith("number box #"):
                self.problems.append(f"{label} has no label")
            field = box.locator("input").first
            if field.is_disabled():
                continue
            try:
                typed = str(int(float(field.input_value())) + 1)
            except ValueError:
                continue

            def act(field=field, typed=typed):
                field.fill(typed)
                field.press("Enter")

            # a number box may only feed a button (a seed for Run): no change is fine, an error is not
            self.expect_change(f"number box '{label}' (typed {typed})", act, timeout_ms=1_500)

    def figures(self) -> None:
        for info in self.area.evaluate("""a => Array.from(a.querySelectorAll('img')).map(i => ({
                 w: i.getBoundingClientRect().width, nw: i.naturalWidth, nh: i.naturalHeight, alt: i.alt}))"""):
            if info["nw"] < MIN_NATURAL_WIDTH:
                self.problems.append(f"figure is only {info['nw']}×{info['nh']} px: too small to read")
            if info["w"] < MIN_RENDERED_WIDTH:
                self.problems.append(f"figure is shown only {info['w']:.0f} px wide at the default zoom")
            elif info["nw"] and info["w"] / info["nw"] < MIN_SCALE:
                self.problems.append(f"figure of {info['nw']} px is shrunk to {info['w']:.0f} px: text gets too small")

    def shoot(self, step: str) -> None:
        safe = re.sub(r"[^\w.-]+", "_", step).strip("_")
        self.area.scroll_into_view_if_needed()
        self.area.screenshot(path=str(self.shots / f"cell{self.cell:02d}-{safe}.png"))


def _duplicate_widget_views(nb) -> list[str]:
    """Cells that display the same widget model more than once (e.g. displayed and also returned)."""
    return nb.page.evaluate("""() => {
        const w = window.jupyterapp.shell.currentWidget; const out = [];
        w.content.widgets.forEach((c, i) => {
          if (c.model.type !== 'code') return;
          const ids = c.model.outputs.toJSON().map(o => o.data && o.data['application/vnd.jupyter.widget-view+json'])
                        .filter(Boolean).map(d => d.model_id);
          if (new Set(ids).size !== ids.length) out.push(`cell ${i}: ${ids.length} views of ${new Set(ids).size} widget(s)`);
        });
        return out; }""")


def _unrendered_widget_reprs(nb) -> list[str]:
    """text/plain outputs such as ``VBox(children=(...))``: what shows when the widget extension is missing."""
    return nb.page.eval_on_selector_all(
        ".jp-NotebookPanel:not(.lm-mod-hidden) .jp-OutputArea-output[data-mime-type='text/plain']",
        r"els => els.map(e => e.textContent.trim()).filter(t => /^(\w*Box|\w*Slider|\w*Widget|Image|Button)\(/.test(t))")


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_master_runs_and_every_control_works(name, open_notebook, artifacts):
    shots = artifacts / Path(name).stem
    shots.mkdir(parents=True, exist_ok=True)
    for old in shots.glob("*.png"):
        old.unlink()
    nb = open_notebook(f"masters/{name}")
    console_before = len(nb.console)
    t0 = time.perf_counter()
    nb.run_all()
    print(f"{name}: opened; Run All Cells took {time.perf_counter() - t0:.1f} s")
    nb.page.screenshot(path=str(shots / "notebook-after-run-all.png"), full_page=False)

    errors = nb.error_outputs()
    assert not errors, f"{name}: error output after Run All Cells:\n" + "\n---\n".join(errors)
    assert not nb.widget_errors(), f"{name}: a widget failed to display: {nb.widget_errors()}"
    assert not _unrendered_widget_reprs(nb), (
        f"{name}: widgets shown as plain text (is the ipywidgets lab extension missing?): "
        f"{_unrendered_widget_reprs(nb)}")
    duplicates = _duplicate_widget_views(nb)
    assert not duplicates, (f"{name}: the same widget is displayed twice in one cell ({duplicates}); "
                            "a cell ending in `l5.widgets.show(...)` also displays its return value: end it with `;`")

    problems = []
    for cell in nb.widget_cells():
        ex = Exerciser(nb, cell, shots, name)
        ex.shoot("initial")
        ex.figures()
        ex.sliders()
        ex.buttons()
        ex.others()
        problems += [f"cell {cell}: {p}" for p in ex.problems]
        print(f"{name} cell {cell}: " + "; ".join(ex.log))
    errors = nb.error_outputs()
    assert not errors, f"{name}: error output after using the widgets:\n" + "\n---\n".join(errors)
    assert not problems, f"{name}:\n" + "\n".join(problems)
    js_errors = [c for c in nb.console[console_before:] if "pageerror" in c]
    assert not js_errors, f"{name}: JavaScript errors: {js_errors}"
