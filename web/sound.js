// Footfalls heard: a short tone for each touchdown the page asks for, its pitch the leg's
// (crates/session/src/page/announce.rs). The audio context is made on the user's click of the
// sound button, never before: browsers allow sound only after a gesture, and the page is silent
// by default.
(() => {
  let context = null;
  window.carausiusSound = {
    start() {
      context ??= new AudioContext();
      context.resume();
    },
    tone(hz) {
      if (!context) return;
      const t = context.currentTime;
      const osc = context.createOscillator();
      const gain = context.createGain();
      osc.frequency.value = hz;
      gain.gain.setValueAtTime(0.15, t);
      gain.gain.exponentialRampToValueAtTime(0.001, t + 0.12);
      osc.connect(gain).connect(context.destination);
      osc.start(t);
      osc.stop(t + 0.13);
    },
  };
})();
