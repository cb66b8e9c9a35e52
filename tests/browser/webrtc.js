// Every frame of a page the browser check opens gets this before its own scripts: a peer
// connection (WebRTC) is reported with its ICE servers (to tests/browser.py, by the binding
// __bookWebRTC), and so is every ICE candidate it gathers (with the browser's flags there is
// none to gather); window.__bookPeers keeps them, for bookCheck.iceGathered.
(() => {
  for (const name of ['RTCPeerConnection', 'webkitRTCPeerConnection']) {
    const Original = window[name];
    if (typeof Original !== 'function') continue;
    const Watched = function (config, ...rest) {
      const servers = ((config && config.iceServers) || []).map(s => s.urls);
      window.__bookWebRTC('peer connection to ' + JSON.stringify(servers).slice(0, 100));
      const pc = new Original(config, ...rest);
      (window.__bookPeers = window.__bookPeers || []).push(pc);
      pc.addEventListener('icecandidate', e => {
        if (e.candidate && e.candidate.candidate)
          window.__bookWebRTC('candidate ' + e.candidate.candidate.slice(0, 80));
      });
      return pc;
    };
    Watched.prototype = Original.prototype;
    Object.setPrototypeOf(Watched, Original);
    window[name] = Watched;
  }
})();
