name: xhand
