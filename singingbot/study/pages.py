"""The participant's and the admin's HTML pages (no templates engine: the pages take only numbers and fixed text)."""

import html

CRITERIA_TEXT = (
    ("realism", "Realism", "Are the expressions real, or do they lack a sense of reality?"),
    ("resonance", "Resonance", "Is the character rich in emotions?"),
    ("lipsync", "Lip-sync", "Is the lip shape consistent with the audio?"),
)

_STYLE = """
body { font-family: system-ui, sans-serif; max-width: 56rem; margin: 2rem auto; padding: 0 1rem; line-height: 1.45; }
video { width: 100%; max-width: 40rem; background: #000; display: block; margin: 0.5rem 0; }
fieldset { border: 1px solid #bbb; margin: 0.6rem 0; }
label { margin-right: 1rem; }
button { font-size: 1rem; padding: 0.4rem 1.2rem; }
button[aria-disabled="true"] { opacity: 0.45; }
#warning { color: #a00; font-weight: bold; border: 2px solid #a00; padding: 0.5rem; }
"""


def _page(title: str, body: str) -> str:
    return (
        f'<!doctype html>\n<html lang="en"><head><meta charset="utf-8"><title>{html.escape(title)}</title>'
        f'<meta name="viewport" content="width=device-width, initial-scale=1"><style>{_STYLE}</style></head>'
        f"<body>\n{body}\n</body></html>\n"
    )


def consent_page(n_questions: int, clip_s: float) -> str:
    """The first page: what the study is, what is stored, and the consent button."""
    body = f"""<h1>Robot singing: a listening and viewing study</h1>
<p>You will see {n_questions} short clips ({clip_s:g} s each) of a robot face singing, with sound. Please use
headphones or speakers. For each clip, rate three items from 1 (worst) to 5 (best). You can go on to the
next clip only after watching the whole clip and rating all three items.</p>
<p><strong>What is stored:</strong> your ratings, how long each clip played and when you answered, under a random
identifier kept in a cookie of this browser. No name, e-mail or IP address is stored. You can stop at any time;
unfinished answers are not used. If you reload the page you continue where you were.</p>
<p><label><input type="checkbox" id="agree"> I agree to take part and to have my anonymous ratings used for research.</label></p>
<p id="warning" role="alert" hidden></p>
<button id="start">Start the study</button>
<script>
document.getElementById('start').addEventListener('click', async () => {{
  const warning = document.getElementById('warning');
  if (!document.getElementById('agree').checked) {{
    warning.textContent = 'Please tick the consent box to take part.'; warning.hidden = false; return;
  }}
  const r = await fetch('/api/consent', {{method: 'POST', headers: {{'Content-Type': 'application/json'}},
                                          body: JSON.stringify({{consent: true}})}});
  if (r.ok) {{ window.location = '/survey'; }}
  else {{ warning.textContent = (await r.json()).error; warning.hidden = false; }}
}});
</script>"""
    return _page("Robot singing study", body)


def survey_page(reference: bool) -> str:
    """The question page; the script fetches the current question, gates "Next" and posts the answer."""
    fields = []
    for key, name, question in CRITERIA_TEXT:
        radios = "".join(
            f'<label><input type="radio" name="{key}" value="{v}" id="{key}-{v}"> {v}</label>' for v in range(1, 6)
        )
        fields.append(f'<fieldset id="{key}"><legend><strong>{name}:</strong> {question}</legend>{radios}</fieldset>')
    hint = (
        "<p>Left: the reference performance. Right: the robot. Rate the robot against the reference.</p>"
        if reference
        else ""
    )
    criteria = ", ".join(f"'{k}'" for k, _, _ in CRITERIA_TEXT)
    body = f"""<h1>Robot singing study</h1>
<section id="question">
<p id="progress">Question <span id="qnum">-</span> of <span id="qtotal">-</span></p>
{hint}
<video id="clip" playsinline preload="auto"></video>
<p><button id="play">Play clip</button> <span id="watch-status">Press "Play clip", watch the whole clip, then rate it.</span></p>
{"".join(fields)}
<p id="warning" role="alert" hidden></p>
<button id="next" aria-disabled="true">Next</button>
</section>
<section id="done" hidden><h2>Thank you!</h2><p>All your answers are stored. You can close this page.</p></section>
<script>
const CRITERIA = [{criteria}];
const video = document.getElementById('clip'), next = document.getElementById('next');
const warning = document.getElementById('warning'), status = document.getElementById('watch-status');
let state = null, ended = false, busy = false;
function playedSeconds() {{
  let s = 0;
  for (let i = 0; i < video.played.length; i++) s += video.played.end(i) - video.played.start(i);
  return s;
}}
function rating(c) {{ const el = document.querySelector('input[name="' + c + '"]:checked'); return el ? Number(el.value) : null; }}
function ready() {{ return ended && CRITERIA.every(c => rating(c) !== null); }}
function refresh() {{
  next.setAttribute('aria-disabled', ready() ? 'false' : 'true');
  if (ready()) warning.hidden = true;
}}
function warn(text) {{ warning.textContent = text; warning.hidden = false; }}
video.addEventListener('ended', () => {{ ended = true; status.textContent = 'Clip watched.'; refresh(); }});
document.getElementById('play').addEventListener('click', () => video.play());
document.querySelectorAll('input[type=radio]').forEach(r => r.addEventListener('change', refresh));
next.addEventListener('click', async () => {{
  if (busy) return;
  const missing = CRITERIA.filter(c => rating(c) === null);
  if (!ended && missing.length) {{ warn('Please watch the whole clip and rate all three items before going on.'); return; }}
  if (!ended) {{ warn('Please watch the whole clip before going on.'); return; }}
  if (missing.length) {{ warn('Please rate all three items before going on.'); return; }}
  busy = true;
  const body = {{position: state.position, watched_s: playedSeconds()}};
  CRITERIA.forEach(c => body[c] = rating(c));
  try {{
    const r = await fetch('/api/answer', {{method: 'POST', headers: {{'Content-Type': 'application/json'}},
                                          body: JSON.stringify(body)}});
    if (!r.ok) {{ warn((await r.json()).error); return; }}
    await load();
  }} finally {{ busy = false; }}
}});
async function load() {{
  const r = await fetch('/api/state');
  if (r.status === 401) {{ window.location = '/'; return; }}
  state = await r.json();
  document.getElementById('qtotal').textContent = state.total;
  if (state.done) {{
    document.getElementById('question').hidden = true; document.getElementById('done').hidden = false; return;
  }}
  document.getElementById('qnum').textContent = state.position + 1;
  document.body.dataset.position = state.position;
  ended = false; warning.hidden = true;
  document.querySelectorAll('input[type=radio]').forEach(el => el.checked = false);
  video.src = state.clip; video.load(); refresh();
  status.textContent = 'Press "Play clip", watch the whole clip, then rate it.';
}}
load();
</script>"""
    return _page("Robot singing study", body)


def admin_page(counts: dict[str, int], n_questions: int) -> str:
    """The admin view: submission counts only (never ratings, methods or participant ids)."""
    body = f"""<h1>Study status</h1>
<table>
<tr><th align="left">Complete submissions (all {n_questions} questions)</th><td id="complete">{counts["complete"]}</td></tr>
<tr><th align="left">Participants who consented</th><td id="participants">{counts["participants"]}</td></tr>
<tr><th align="left">Answers stored</th><td id="answers">{counts["answers"]}</td></tr>
</table>
<p>Table II: <code>singingbot study report --db RESPONSES.sqlite</code> on the server.</p>"""
    return _page("Study status", body)
