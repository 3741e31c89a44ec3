// The page is a thin client: it shows the frames the server renders and forwards pointer, wheel and keyboard
// events, in frame pixels, to ImGui on the server. All controls are ImGui widgets drawn into the frame.
'use strict';
(() => {
  const img = document.getElementById('view');
  const status = document.getElementById('status');
  const info = document.getElementById('info');
  let frameW = 0, frameH = 0, seq = 0, queue = [], sending = false, lastUrl = null;

  function setStatus(text, error) {
    status.textContent = text;
    status.className = error ? 'error' : '';
  }

  // Page coordinates → frame pixels (the image is scaled to fit the window).
  function pos(ev) {
    const r = img.getBoundingClientRect();
    const sx = frameW / r.width, sy = frameH / r.height;
    return { x: Math.max(0, Math.min(frameW - 1, (ev.clientX - r.left) * sx)),
             y: Math.max(0, Math.min(frameH - 1, (ev.clientY - r.top) * sy)) };
  }
  function mods(ev) { return { ctrl: ev.ctrlKey || ev.metaKey, shift: ev.shiftKey, alt: ev.altKey }; }

  function push(e) {
    // Consecutive moves collapse into the newest; everything else is kept in order.
    const last = queue[queue.length - 1];
    if (e.type === 'move' && last && last.type === 'move') queue[queue.length - 1] = e;
    else queue.push(e);
    flush();
  }
  async function flush() {
    if (sending || queue.length === 0) return;
    sending = true;
    const batch = queue.splice(0, 500);
    try {
      const r = await fetch('/api/input', { method: 'POST', headers: { 'Content-Type': 'application/json' },
                                            body: JSON.stringify({ events: batch }) });
      if (!r.ok) setStatus('input refused: ' + (await r.text()), true);
    } catch (err) {
      setStatus('server unreachable: ' + err, true);
    }
    sending = false;
    if (queue.length) flush();
  }

  async function frames() {
    while (true) {
      try {
        const r = await fetch('/api/frame?after=' + seq + '&wait=2000', { cache: 'no-store' });
        if (r.status === 200) {
          seq = Number(r.headers.get('X-Frame-Seq')) || seq + 1;
          const url = URL.createObjectURL(await r.blob());
          await new Promise((ok) => { img.onload = ok; img.onerror = ok; img.src = url; });
          if (lastUrl) URL.revokeObjectURL(lastUrl);
          lastUrl = url;
          img.dataset.seq = String(seq);
          setStatus('frame ' + seq);
        } else if (r.status === 503) {
          // Too many long polls wait already (other tabs): come back when the server says.
          const after = Number(r.headers.get('Retry-After')) || 1;
          await new Promise((ok) => setTimeout(ok, 1000 * Math.min(after, 10)));
        } else if (r.status !== 204) {
          setStatus('frame request failed: ' + r.status, true);
          await new Promise((ok) => setTimeout(ok, 1000));
        }
      } catch (err) {
        setStatus('server unreachable, retrying…', true);
        await new Promise((ok) => setTimeout(ok, 1000));
      }
    }
  }

  async function start() {
    const st = await (await fetch('/api/state', { cache: 'no-store' })).json();
    frameW = st.view.width;
    frameH = st.view.height;
    info.textContent = st.source + ' — ' + st.renderer;
    img.width = frameW;
    img.height = frameH;
    frames();
  }

  img.addEventListener('pointermove', (ev) => push({ type: 'move', ...pos(ev), ...mods(ev) }));
  img.addEventListener('pointerdown', (ev) => {
    img.focus();
    img.setPointerCapture(ev.pointerId);
    push({ type: 'down', button: Math.min(ev.button, 2), ...pos(ev), ...mods(ev) });
    ev.preventDefault();
  });
  img.addEventListener('pointerup', (ev) => push({ type: 'up', button: Math.min(ev.button, 2), ...pos(ev), ...mods(ev) }));
  img.addEventListener('contextmenu', (ev) => ev.preventDefault());
  img.addEventListener('wheel', (ev) => {
    // ImGui counts notches, positive away from the user; browsers give pixels (≈100 a notch), positive towards.
    const unit = ev.deltaMode === 1 ? 3 : ev.deltaMode === 2 ? 0.1 : 100;
    push({ type: 'wheel', ...pos(ev), dy: Math.max(-20, Math.min(20, -ev.deltaY / unit)), ...mods(ev) });
    ev.preventDefault();
  }, { passive: false });
  img.addEventListener('keydown', (ev) => {
    push({ type: 'key_down', key: ev.key, ...mods(ev) });
    if (ev.key.length === 1 && !ev.ctrlKey && !ev.metaKey) push({ type: 'text', text: ev.key });
    if (ev.key === 'Tab' || ev.key === ' ' || ev.key.startsWith('Arrow')) ev.preventDefault();
  });
  img.addEventListener('keyup', (ev) => push({ type: 'key_up', key: ev.key, ...mods(ev) }));

  start().catch((err) => setStatus('could not reach the viewer: ' + err, true));
})();
