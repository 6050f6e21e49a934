// Boot the wasm app, register the service worker (offline use), and wire the panic box's buttons.
import init from './tirelab.js';

const STATE_KEYS = ['egui_memory_ron', 'tirelab_state', 'app'];

function showError(text) {
  const loading = document.getElementById('loading');
  if (loading) {
    loading.textContent = text;
    loading.className = 'error';
  }
}

document.getElementById('reload').addEventListener('click', () => location.reload());
document.getElementById('reset_state').addEventListener('click', () => {
  try {
    for (const k of STATE_KEYS) localStorage.removeItem(k);
    for (let i = localStorage.length - 1; i >= 0; i--) {
      const k = localStorage.key(i);
      if (k && k.startsWith('egui')) localStorage.removeItem(k);
    }
  } catch (e) { /* storage may be unavailable; reloading still helps */ }
  location.reload();
});

if ('serviceWorker' in navigator && location.protocol !== 'file:') {
  navigator.serviceWorker.register('sw.js').catch((e) => console.warn('offline cache unavailable:', e));
}

init().catch((e) => showError('tirelab could not start: ' + (e && e.message ? e.message : e)));
