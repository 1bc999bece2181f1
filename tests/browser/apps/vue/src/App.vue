<script setup>
import { ref } from 'vue';

// ?backend=webgpu or ?backend=webgl2 picks the renderer (the default: WebGPU where it works).
const backend = new URLSearchParams(location.search).get('backend') ?? undefined;
const expressions = ['smile', 'surprise', 'mouth-open'];
const expression = ref('');
const status = ref('loading');
const shown = ref('');
</script>

<template>
  <main>
    <!-- Vue listens with addEventListener under the names as written: @load, @error, @expression-change. -->
    <pde-face
      :backend="backend"
      :expression="expression"
      alt="A face"
      background="#ffffff"
      style="display: block; width: 300px; height: 300px"
      @load="status = $event.detail.renderer"
      @error="status = `error: ${$event.detail.type}: ${$event.detail.message}`"
      @expression-change="shown = $event.detail.expression"
    />
    <p>
      <button v-for="name in expressions" :key="name" type="button" @click="expression = name">{{ name }}</button>
    </p>
    <p>
      Renderer: <output id="status">{{ status }}</output>; expression: <output id="shown">{{ shown }}</output>
    </p>
  </main>
</template>
