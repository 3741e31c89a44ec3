// The page is a thin client: it shows the frames the server renders and forwards pointer, wheel and keyboard
// events, in frame pixels, to ImGui on the server. All controls are ImGui widgets drawn into the frame; the
// one thing drawn by the page is the value probe next to the cursor (GET /api/probe on the newest frame).
// The server inlines its newest frame in the page (so that a page whose script has not run shows the view)
// and applies the view an address's query names (GET /?field=dn1&slice=4…); the page keeps its address
// equal to the view it shows (each frame's X-View-Query), so that the address can be shared.
'use strict';
(() => {
  const img = document.getElementById('view');
  const status = document.getElementById('status');
  const info = document.getElementById('info');
  const probe = document.getElementById('probe');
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

  // The probe: what the map shows under the pointer (value ± error, x and z in mm in the field's axes, the
  // slice), asked for again on each pointer move and each new frame; one request at a time, the newest
  // position.
  let pointer = null, hovering = false, probing = false, probeWanted = false;
  // value ± error with the error to two significant figures and the value to the same decimal place.
  function valueText(v, e) {
    if (v === null || v === undefined) return 'no data';
    if (e === null || e === undefined || !(e > 0)) return `${Number(v).toPrecision(3)} ± –`;
    const d = 1 - Math.floor(Math.log10(e));
    if (d > 8) return `${v.toExponential(2)} ± ${e.toExponential(1)}`;
    const step = 10 ** -d, r = Math.round(v / step) * step || 0;  // || 0: no "-0.00"
    return d >= 0 ? `${r.toFixed(d)} ± ${e.toFixed(d)}` : `${r.toFixed(0)} ± ${(Math.round(e / step) * step).toFixed(0)}`;
  }
  function placeProbe() {
    if (!pointer) return;
    const pad = 14, w = probe.offsetWidth, h = probe.offsetHeight;
    const left = pointer.cx + pad + w > window.innerWidth ? pointer.cx - pad - w : pointer.cx + pad;
    const top = pointer.cy + pad + h > window.innerHeight ? pointer.cy - pad - h : pointer.cy + pad;
    probe.style.left = Math.max(0, left) + 'px';
    probe.style.top = Math.max(0, top) + 'px';
  }
  function showProbe(p) {
    if (!hovering || !p || !p.over_map) {
      probe.hidden = true;
      return;
    }
    probe.textContent = `${p.label} = ${valueText(p.value, p.error)}${p.units ? ' ' + p.units : ''}\n` +
                        `x = ${p.x_mm.toFixed(2)} mm, z = ${p.z_mm.toFixed(2)} mm\n` +
                        `slice k = ${p.slice} of ${p.slices}` +
                        (p.occupied ? '\noccupied by an intruder (grey: left out of the colour scale)' : '');
    probe.title = `x: ${p.x_origin || 'origin unknown'}\nz: ${p.z_origin || 'origin unknown'}`;
    probe.hidden = false;
    placeProbe();
  }
  async function askProbe() {
    probeWanted = true;
    if (probing) return;
    probing = true;
    while (probeWanted && pointer && hovering) {
      probeWanted = false;
      try {
        const r = await fetch(`/api/probe?x=${pointer.x.toFixed(1)}&y=${pointer.y.toFixed(1)}`, { cache: 'no-store' });
        showProbe(r.ok ? await r.json() : null);
      } catch {
        showProbe(null);
      }
    }
    probing = false;
    if (!hovering) probe.hidden = true;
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
          showQuery(r.headers.get('X-View-Query'));
          setStatus('frame ' + seq);
          if (hovering) askProbe();  // the slice, the camera or the fields may have changed under the pointer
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

  // The address follows the view without adding to the history (Back leaves the viewer, as ParaView's Web
  // Visualizer does).
  function showQuery(q) {
    if (q && location.search !== '?' + q) history.replaceState(null, '', '?' + q + location.hash);
  }

  async function start() {
    seq = Number(img.dataset.seq || 0);  // the frame inlined in the page
    const st = await (await fetch('/api/state', { cache: 'no-store' })).json();
    showQuery(st.query);
    frameW = st.view.width;
    frameH = st.view.height;
    info.textContent = st.source + ' — ' + st.renderer;
    img.width = frameW;
    img.height = frameH;
    frames();
  }

  img.addEventListener('pointermove', (ev) => {
    const p = pos(ev);
    push({ type: 'move', ...p, ...mods(ev) });
    pointer = { ...p, cx: ev.clientX, cy: ev.clientY };
    hovering = true;
    placeProbe();
    askProbe();
  });
  img.addEventListener('pointerleave', () => {
    hovering = false;
    probe.hidden = true;
  });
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
