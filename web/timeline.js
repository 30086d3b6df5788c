// The stance-time scrubber: slider, play/pause, speed, arrow keys frame by frame, the time
// readout in ms and % of stance, and buttons for the seed 000 instants (IC, LR, MS, PO).

/**
 * @typedef {object} Instant
 * @property {string} name IC, LR, MS or PO
 * @property {string} title what it stands for
 * @property {number} frame index into the stance's frames
 */

/**
 * @typedef {object} TimelineElements
 * @property {HTMLInputElement} slider
 * @property {HTMLButtonElement} play
 * @property {HTMLSelectElement} speed
 * @property {HTMLElement} timeMs
 * @property {HTMLElement} percent
 * @property {HTMLElement} frameLabel
 * @property {HTMLElement} instants container of the instant buttons
 */

export class Timeline {
  /**
   * @param {TimelineElements} elements
   * @param {(frame: number) => void} onFrame called whenever the frame changes
   */
  constructor(elements, onFrame) {
    this.elements = elements;
    this.onFrame = onFrame;
    /** Stance-relative frame times, s. */
    this.timesS = new Float64Array(1);
    this.frame = 0;
    this.playing = false;
    /** @type {number | null} */
    this.lastTick = null;
    /** Playback position, s from stance start (fractional between frames). */
    this.playTimeS = 0;
    elements.slider.addEventListener('input', () => this.seek(Number(elements.slider.value)));
    elements.play.addEventListener('click', () => this.toggle());
    document.addEventListener('keydown', (event) => this.onKey(event));
  }

  /**
   * New stance: times from its first frame and its instants.
   * @param {Float64Array} timesS frame times, s (any origin)
   * @param {Instant[]} instants
   */
  setStance(timesS, instants) {
    const start = timesS.length > 0 ? timesS[0] : 0;
    this.timesS = timesS.map((t) => t - start);
    this.elements.slider.min = '0';
    this.elements.slider.max = String(Math.max(0, timesS.length - 1));
    const container = this.elements.instants;
    container.replaceChildren();
    const last = Math.max(1, timesS.length - 1);
    for (const instant of instants) {
      const button = document.createElement('button');
      button.type = 'button';
      button.textContent = instant.name;
      button.title = `${instant.title}: frame ${instant.frame}`;
      button.dataset.instant = instant.name;
      button.dataset.frame = String(instant.frame);
      button.style.left = `${(100 * instant.frame) / last}%`;
      button.addEventListener('click', () => {
        this.pause();
        this.seek(instant.frame);
      });
      container.append(button);
    }
    this.pause();
    this.seek(Math.min(this.frame, timesS.length - 1));
  }

  get durationS() {
    return this.timesS.length > 0 ? this.timesS[this.timesS.length - 1] : 0;
  }

  /** Shows frame `frame` (clamped) and tells the listener. @param {number} frame */
  seek(frame) {
    const last = this.timesS.length - 1;
    const k = Math.max(0, Math.min(last, Math.round(frame)));
    this.frame = k;
    this.playTimeS = this.timesS[k] ?? 0;
    const { slider, timeMs, percent, frameLabel } = this.elements;
    slider.value = String(k);
    const t = this.timesS[k] ?? 0;
    timeMs.textContent = (t * 1e3).toFixed(0);
    percent.textContent = this.durationS > 0 ? ((100 * t) / this.durationS).toFixed(1) : '0.0';
    frameLabel.textContent = `${k} / ${last}`;
    slider.setAttribute('aria-valuetext', `${(t * 1e3).toFixed(0)} ms, frame ${k}`);
    this.onFrame(k);
  }

  toggle() {
    if (this.playing) this.pause();
    else this.playFromHere();
  }

  playFromHere() {
    if (this.frame >= this.timesS.length - 1) this.seek(0);
    this.playing = true;
    this.lastTick = null;
    this.elements.play.textContent = 'Pause';
    this.elements.play.setAttribute('aria-pressed', 'true');
    requestAnimationFrame((now) => this.tick(now));
  }

  pause() {
    this.playing = false;
    this.elements.play.textContent = 'Play';
    this.elements.play.setAttribute('aria-pressed', 'false');
  }

  /** Advances playback by the elapsed wall time times the speed. @param {number} now ms */
  tick(now) {
    if (!this.playing) return;
    if (this.lastTick !== null) {
      const speed = Number(this.elements.speed.value) || 1;
      this.playTimeS += ((now - this.lastTick) / 1e3) * speed;
    }
    this.lastTick = now;
    if (this.playTimeS >= this.durationS) {
      this.seek(this.timesS.length - 1);
      this.pause();
      return;
    }
    // The last frame at or before the playback time.
    let k = this.frame;
    while (k + 1 < this.timesS.length && this.timesS[k + 1] <= this.playTimeS) k += 1;
    if (k !== this.frame) {
      const keep = this.playTimeS;
      this.seek(k);
      this.playTimeS = keep;
    }
    requestAnimationFrame((next) => this.tick(next));
  }

  /** Arrow keys step frames, space plays, unless typing in a field. @param {KeyboardEvent} event */
  onKey(event) {
    const target = event.target;
    if (
      target instanceof HTMLInputElement && target.type !== 'range' && target.type !== 'checkbox' ||
      target instanceof HTMLSelectElement ||
      target instanceof HTMLTextAreaElement
    ) {
      return;
    }
    if (event.key === 'ArrowRight' || event.key === 'ArrowLeft') {
      event.preventDefault();
      this.pause();
      this.seek(this.frame + (event.key === 'ArrowRight' ? 1 : -1));
    } else if (event.key === ' ' && !(target instanceof HTMLButtonElement)) {
      event.preventDefault();
      this.toggle();
    }
  }
}
