"""``adaptarm explore``: the controller live in the browser.

A local Panel (Bokeh) page whose controls are generated from the config's schema
(:mod:`adaptarm.explore.controls`); every change reruns :func:`adaptarm.simulate`
off the page's thread, the latest only (:mod:`adaptarm.explore.runner`), and redraws
the plots (:mod:`adaptarm.explore.plots`), the metrics (:mod:`adaptarm.explore.table`)
and the arm (:mod:`adaptarm.explore.arm`). The page: :mod:`adaptarm.explore.page`;
its server: :mod:`adaptarm.explore.serve`; what its save buttons write:
:mod:`adaptarm.explore.saving`. Panel is imported only by the page and the server.
"""
