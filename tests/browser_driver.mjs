// Debian's Chromium driven by playwright-core (a devDependency of src/report/web), for the browser
// tests of the report (tests/report) and of tilesets (tests/tiles). Either is missing: exit 77
// (CTest's SKIP_RETURN_CODE) saying which, or 1 under TERRAINFO_REQUIRE_TEST_DEPS=1, where
// bash setup.sh test has installed both.
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

const SKIP = process.env.TERRAINFO_REQUIRE_TEST_DEPS === '1' ? 1 : 77;
const SKIP_WORD = SKIP === 1 ? 'FAIL (required by bash setup.sh test)' : 'SKIP';

// { chromium, chromiumPath }: playwright-core's launcher and the browser it launches.
export function loadChromium() {
  const chromiumPath = process.env.TERRAINFO_CHROMIUM || '/usr/bin/chromium';
  if (!fs.existsSync(chromiumPath)) {
    console.log(`${SKIP_WORD}: ${chromiumPath} not installed (apt-get install chromium, or bash setup.sh test)`);
    process.exit(SKIP);
  }
  const here = path.dirname(fileURLToPath(import.meta.url));
  try {
    const require = createRequire(path.join(here, '../src/report/web/package.json'));
    return { chromium: require('playwright-core').chromium, chromiumPath };
  } catch (e) {
    console.log(SKIP_WORD + ': playwright-core not installed (npm ci in src/report/web): ' + e.message);
    process.exit(SKIP);
  }
}
