// The dashboard's entry: a hash router over six views (jobs, new job, a job's page, comparison,
// the studies, a study's page). Hash routes (#/, #/new, #/jobs/7, #/compare, #/studies,
// #/studies/3) need nothing from the daemon beyond serving index.html at /.
import 'uplot/dist/uPlot.min.css';
import './style.css';
import { mountJobs } from './jobs-view.js';
import { mountNewJob } from './new-job-view.js';
import { mountJob } from './job-view.js';
import { mountCompare } from './compare-view.js';
import { mountStudy } from './study-view.js';
import { mountStudies } from './studies-view.js';
import { studyCurves } from './study-curves.js';

const app = document.getElementById('app');
let cleanup = null;

function route() {
  const hash = location.hash.replace(/^#/, '') || '/';
  if (cleanup) cleanup();
  cleanup = null;
  app.replaceChildren();
  let nav = 'jobs';
  let m;
  if (hash === '/new' || hash.startsWith('/new?')) {
    nav = 'new';
    cleanup = mountNewJob(app, new URLSearchParams(hash.split('?')[1] || ''));
  } else if (hash === '/compare' || hash.startsWith('/compare?')) {
    nav = 'compare';
    cleanup = mountCompare(app, new URLSearchParams(hash.split('?')[1] || ''));
  } else if (hash === '/studies' || hash.startsWith('/studies?')) {
    nav = 'studies';
    cleanup = mountStudies(app, new URLSearchParams(hash.split('?')[1] || ''));
  } else if ((m = hash.match(/^\/studies\/(\d+)$/))) {
    nav = 'studies';
    cleanup = mountStudy(app, Number(m[1]), studyCurves);
  } else if ((m = hash.match(/^\/jobs\/(\d+)$/))) {
    cleanup = mountJob(app, Number(m[1]));
  } else {
    cleanup = mountJobs(app);
  }
  for (const a of document.querySelectorAll('[data-nav]')) {
    a.classList.toggle('active', a.dataset.nav === nav);
    if (a.dataset.nav === nav) a.setAttribute('aria-current', 'page'); else a.removeAttribute('aria-current');
  }
  window.scrollTo(0, 0);
}

window.addEventListener('hashchange', route);
route();
